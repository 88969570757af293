/* PDFRAC tools/graded_waves: the energy a change of resolution reflects.
   A plane P-wave pulse (Gaussian displacement of width lambda / 4, right-going) crosses a
   strip of 2D bond-based PD (plane stress, constant micromodulus, HHB partial volumes,
   m = 3 at every level) from a launch region of one spacing into a region 2x or 4x finer
   (or coarser); the strip is periodic along y. The same run on a uniform strip of the
   launch spacing is the reference: the energy of the difference of the two fields in the
   launch region, once the pulse has left it, is the reflected energy, given as a share of
   the pulse's energy. Each bond rule of core/horizon_rule.h, with and without the
   patch-test correction.

   usage: graded_waves [--ratio 2|4] [--lambda L] [--direction cf|fc] [--rule R|all]
                       [--correct 0|1|both]
   lambda in horizons of the launch region (default 10). */

#include "core/graded_lattice.h"
#include "core/horizon_rule.h"
#include "core/partial_volume.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kM = 3;
constexpr double kE = 72.0e9, kRho = 2440.0;

struct Options {
  int ratio = 2;
  double lambda = 10.0;
  bool coarse_to_fine = true;
  std::string rule = "all", correct = "both";
};

struct Bond {
  int i, j;
  double r0, xi[2], cw;    // reference length and vector (minimum image in y), c w
};

struct Strip {
  std::vector<pdfrac::GradedNode> nodes;
  std::vector<Bond> bonds;
  double length, width, interface_x;
  double beta_lo = 1.0, beta_hi = 1.0;    // the correction's range of bond factors
};

// launch spacing 1 (dx_a), the other region's spacing dx_a / ratio or dx_a * ratio
Strip make_strip(const Options &o, bool uniform, pdfrac::HorizonRule rule, bool correct)
{
  const double launch_dx = 1.0;
  const double horizon = kM * launch_dx;
  const double lambda = o.lambda * horizon;
  const double la = 4.0 * lambda, lb = 3.0 * lambda;
  const int levels = o.ratio == 4 ? 2 : 1;
  Strip s;
  s.width = 8.0 * (o.coarse_to_fine ? launch_dx : launch_dx * o.ratio);
  s.length = std::ceil((la + lb) / (launch_dx * o.ratio)) * launch_dx * o.ratio;
  s.interface_x = la;
  pdfrac::GradedBox body;
  body.hi[0] = s.length;
  body.hi[1] = s.width;
  // the coarsest spacing of the strip, and the zones that refine the finer part
  const double dx0 = o.coarse_to_fine ? launch_dx : launch_dx * o.ratio;
  std::vector<pdfrac::GradedZone> zones;
  if (!uniform)
    for (int level = 1; level <= levels; level++) {
      pdfrac::GradedZone z;
      z.level = level;
      z.box.lo[0] = o.coarse_to_fine ? la : 0.0;
      z.box.hi[0] = o.coarse_to_fine ? s.length : la;
      z.box.hi[1] = s.width;
      zones.push_back(z);
    }
  if (uniform && !o.coarse_to_fine)
    for (int level = 1; level <= levels; level++) {
      pdfrac::GradedZone z;
      z.level = level;
      z.box.hi[0] = s.length;
      z.box.hi[1] = s.width;
      zones.push_back(z);
    }
  s.nodes = pdfrac::GradedLattice(2, body, dx0, zones).nodes();
  const int n = (int) s.nodes.size();
  auto cutoff = [](double h) { return h + 0.5 * h / kM; };
  // cell binning along x (the strip is narrow)
  const double reach = kM * dx0 * 1.2 + dx0;
  const int nbin = (int) std::ceil(s.length / reach);
  std::vector<std::vector<int>> bins(nbin);
  for (int i = 0; i < n; i++)
    bins[std::min(nbin - 1, (int) (s.nodes[i].x[0] / reach))].push_back(i);
  std::vector<pdfrac::PatchBond> patch;
  for (int bi = 0; bi < nbin; bi++)
    for (int bj = bi; bj <= std::min(nbin - 1, bi + 1); bj++)
      for (int i : bins[bi])
        for (int j : bins[bj]) {
          if (bi == bj && j <= i) continue;
          const pdfrac::GradedNode &a = s.nodes[i], &b = s.nodes[j];
          double xi[2] = {b.x[0] - a.x[0], b.x[1] - a.x[1]};
          xi[1] -= s.width * std::round(xi[1] / s.width);
          const double r0 = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1]);
          pdfrac::HorizonBond hb[2];
          const int nb = pdfrac::horizon_bonds(rule, kM * a.dx, kM * b.dx, r0, cutoff, hb);
          double cw = 0.0;
          for (int k = 0; k < nb; k++) {
            const double h = hb[k].horizon;
            cw += hb[k].share * 9.0 * kE / (kPi * h * h * h) *
                  pdfrac::volume_fraction(pdfrac::VolumeRule::HHB, r0, h, 0.5 * (a.dx + b.dx));
          }
          if (cw <= 0.0) continue;
          s.bonds.push_back({i, j, r0, {xi[0], xi[1]}, cw});
          patch.push_back({i, j, {xi[0] / r0, xi[1] / r0}, cw * b.volume, cw * a.volume});
        }
  if (correct && !uniform) {
    std::vector<char> held(n, 0);
    for (int i = 0; i < n; i++)
      held[i] = s.nodes[i].x[0] > 2.0 * reach && s.nodes[i].x[0] < s.length - 2.0 * reach;
    const pdfrac::PatchCorrection c = pdfrac::patch_correction(2, n, patch, held, 1e-10, 2000);
    for (size_t b = 0; b < s.bonds.size(); b++) {
      s.bonds[b].cw *= c.beta[b];
      s.beta_lo = std::min(s.beta_lo, c.beta[b]);
      s.beta_hi = std::max(s.beta_hi, c.beta[b]);
    }
  }
  return s;
}

struct State {
  std::vector<double> u, v, f;
};

void forces(const Strip &s, State &st)
{
  std::fill(st.f.begin(), st.f.end(), 0.0);
  for (const Bond &b : s.bonds) {
    const double y0 = b.xi[0] + st.u[2 * b.j] - st.u[2 * b.i];
    const double y1 = b.xi[1] + st.u[2 * b.j + 1] - st.u[2 * b.i + 1];
    const double r = std::sqrt(y0 * y0 + y1 * y1);
    const double a = b.cw * (r / b.r0 - 1.0) / r;
    st.f[2 * b.i] += a * s.nodes[b.j].volume * y0;
    st.f[2 * b.i + 1] += a * s.nodes[b.j].volume * y1;
    st.f[2 * b.j] -= a * s.nodes[b.i].volume * y0;
    st.f[2 * b.j + 1] -= a * s.nodes[b.i].volume * y1;
  }
}

// the right-going pulse of width lambda / 4 centred at x0: u = A g, v = -c dg/dx
State launch(const Strip &s, double x0, double lambda)
{
  const int n = (int) s.nodes.size();
  State st{std::vector<double>(2 * n, 0.0), std::vector<double>(2 * n, 0.0),
           std::vector<double>(2 * n, 0.0)};
  const double sigma = 0.25 * lambda, amplitude = 1.0e-6;
  const double c = std::sqrt(9.0 * kE / (8.0 * kRho));
  for (int i = 0; i < n; i++) {
    const double z = (s.nodes[i].x[0] - x0) / sigma;
    const double g = amplitude * std::exp(-z * z);
    st.u[2 * i] = g;
    st.v[2 * i] = -c * (-2.0 * z / sigma) * g;
  }
  return st;
}

// energy of the field w = (du, dv) over the nodes with x < xmax: kinetic and the bonds
// between two of them
double energy(const Strip &s, const std::vector<double> &du, const std::vector<double> &dv,
              double xmax)
{
  double e = 0.0;
  for (size_t i = 0; i < s.nodes.size(); i++)
    if (s.nodes[i].x[0] < xmax)
      e += 0.5 * kRho * s.nodes[i].volume * (dv[2 * i] * dv[2 * i] + dv[2 * i + 1] * dv[2 * i + 1]);
  for (const Bond &b : s.bonds) {
    if (s.nodes[b.i].x[0] >= xmax || s.nodes[b.j].x[0] >= xmax) continue;
    // the linearised stretch of the bond
    const double st =
        ((du[2 * b.j] - du[2 * b.i]) * b.xi[0] + (du[2 * b.j + 1] - du[2 * b.i + 1]) * b.xi[1]) /
        (b.r0 * b.r0);
    e += 0.5 * b.cw * st * st * b.r0 * s.nodes[b.i].volume * s.nodes[b.j].volume;
  }
  return e;
}

void advance(const Strip &s, State &st, double dt, int steps)
{
  const size_t n2 = st.u.size();
  forces(s, st);
  for (int k = 0; k < steps; k++) {
    for (size_t d = 0; d < n2; d++) {
      st.v[d] += 0.5 * dt * st.f[d] / kRho;
      st.u[d] += dt * st.v[d];
    }
    forces(s, st);
    for (size_t d = 0; d < n2; d++) st.v[d] += 0.5 * dt * st.f[d] / kRho;
  }
}

// the reflected share of the pulse energy (and the correction's factors)
double reflected(const Options &o, pdfrac::HorizonRule rule, bool correct, double beta[2])
{
  const double horizon = kM * 1.0, lambda = o.lambda * horizon;
  const Strip graded = make_strip(o, false, rule, correct);
  const Strip uniform = make_strip(o, true, rule, false);
  beta[0] = graded.beta_lo;
  beta[1] = graded.beta_hi;
  const double x0 = 2.0 * lambda, c = std::sqrt(9.0 * kE / (8.0 * kRho));
  State sg = launch(graded, x0, lambda), su = launch(uniform, x0, lambda);
  const double e0 = energy(uniform, su.u, su.v, uniform.length);
  // until the pulse's centre is a wavelength past the interface (the reflection then
  // travels a wavelength back into the launch region, far from its left end)
  double finest = 1e300;
  for (const auto &nd : graded.nodes) finest = std::min(finest, nd.dx);
  const double dt = 0.3 * finest / c;
  const int steps = (int) std::ceil((graded.interface_x + lambda - x0) / c / dt);
  advance(graded, sg, dt, steps);
  advance(uniform, su, dt, steps);
  // the launch region's nodes are the same in both strips, in the same order
  std::vector<double> du(sg.u.size(), 0.0), dv(sg.u.size(), 0.0);
  size_t matched = 0;
  for (size_t i = 0, k = 0; i < graded.nodes.size(); i++) {
    if (graded.nodes[i].x[0] >= graded.interface_x - lambda) continue;
    while (k < uniform.nodes.size() && (uniform.nodes[k].x[0] != graded.nodes[i].x[0] ||
                                        uniform.nodes[k].x[1] != graded.nodes[i].x[1]))
      k++;
    if (k == uniform.nodes.size()) break;
    for (int d = 0; d < 2; d++) {
      du[2 * i + d] = sg.u[2 * i + d] - su.u[2 * k + d];
      dv[2 * i + d] = sg.v[2 * i + d] - su.v[2 * k + d];
    }
    matched++;
  }
  if (matched == 0) {
    std::fprintf(stderr, "graded_waves: no launch-region node matched\n");
    std::exit(1);
  }
  return energy(graded, du, dv, graded.interface_x - lambda) / e0;
}

}    // namespace

int main(int argc, char **argv)
{
  Options o;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = argv[k], val = argv[k + 1];
    if (key == "--ratio")
      o.ratio = std::atoi(val.c_str());
    else if (key == "--lambda")
      o.lambda = std::atof(val.c_str());
    else if (key == "--direction")
      o.coarse_to_fine = val == "cf";
    else if (key == "--rule")
      o.rule = val;
    else if (key == "--correct")
      o.correct = val;
    else {
      std::fprintf(stderr, "graded_waves: unknown option %s\n", key.c_str());
      return 1;
    }
  }
  if (o.ratio != 2 && o.ratio != 4) {
    std::fprintf(stderr, "graded_waves: --ratio must be 2 or 4\n");
    return 1;
  }
  for (const auto &name : pdfrac::horizon_rule_names()) {
    if (o.rule != "all" && o.rule != name) continue;
    pdfrac::HorizonRule rule;
    pdfrac::parse_horizon_rule(name, rule);
    for (int corr = 0; corr < 2; corr++) {
      if ((o.correct == "0" && corr) || (o.correct == "1" && !corr)) continue;
      double beta[2];
      const double r = reflected(o, rule, corr != 0, beta);
      std::printf("%s ratio %d lambda %g horizons rule %-4s correction %s: reflected %.4f %% "
                  "(bond factors %.3f to %.3f)\n",
                  o.coarse_to_fine ? "coarse-to-fine" : "fine-to-coarse", o.ratio, o.lambda,
                  name.c_str(), corr ? "on " : "off", 100.0 * r, beta[0], beta[1]);
      std::fflush(stdout);
    }
  }
  return 0;
}
