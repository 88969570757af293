/* compute pd/jintegral: zero without a crack, path independence around a crack tip, the
   model's own energy release rate from three static solutions, LEFM, the same J per unit
   thickness at any thickness, nodes of unequal volumes, the nonlocal gradient, dynamic
   runs against the discrete J written out here, and the ERRORs. The static solutions come
   from LAMMPS's minimize on a single edge-notched plate (SENT) in plane stress. */

#include "lmp_fixture.h"

#include "core/j_integral.h"
#include "atom.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {
constexpr double kE = 72.0e9;       // Pa
constexpr double kSigma = 1.0e6;    // remote tension, Pa

struct Plate {
  double h = 0.001;          // node spacing
  double m = 3.0;            // horizon / spacing
  double width = 0.04;       // x from 0
  double height = 0.08;      // y from -height/2
  double crack = 0.016;      // from the left edge along y = 0 (0: no crack)
  double thickness = 1.0;    // pair_style pd/bond thickness; node volumes h^2 x thickness
};

// a SENT plate pulled by kSigma on its top and bottom rows (body force sigma / h on one
// row); bonds never break (huge G0), so minimize finds the elastic solution
std::string sent(const Plate &p)
{
  const int nx = (int) std::lround(p.width / p.h), ny = (int) std::lround(p.height / p.h);
  std::string s = "units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map array\n";
  s += format("lattice sq %.17g origin 0.5 0.5 0\n", p.h);
  s += format("region plate block 0 %.0f %.0f %.0f -0.5 0.5\n", nx, -ny / 2, ny / 2);
  s += "create_box 1 plate\ncreate_atoms 1 region plate\n";
  s += format("set group all volume %.17g\nset group all density 2440\n", p.h * p.h * p.thickness);
  s += format("pair_style pd/bond thickness %.17g\n", p.thickness);
  s += format("pair_coeff * * %.17g 1.0e12 %.17g\n", kE, p.m * p.h);
  if (p.crack > 0.0) s += format("fix crack all pd/precrack segment -0.001 0 %.17g 0\n", p.crack);
  s += format("region top block INF INF %.0f %.0f INF INF\n", ny / 2 - 1, ny / 2);
  s += format("region bottom block INF INF %.0f %.0f INF INF\n", -ny / 2, -ny / 2 + 1);
  s += "group top region top\ngroup bottom region bottom\n";
  s += format("fix up top addforce 0 %.17g 0\n", kSigma / p.h);
  s += format("fix down bottom addforce 0 %.17g 0\n", -kSigma / p.h);
  s += "fix_modify up energy yes\nfix_modify down energy yes\n";
  s += "compute W all pd/energy/atom\ncompute U all reduce sum c_W\n";
  s += "thermo_style custom step pe c_U\nthermo 100000\nmin_style cg\nmin_modify dmax 1e-4\n";
  return s;
}

// three squares around the tip (a, 0), each at least one horizon from the boundary;
// without a crack around (17, 6) mm, off the plate's symmetry lines
constexpr double kRadii[3] = {0.006, 0.009, 0.012};
std::string contours(const Plate &p)
{
  const double cx = p.crack > 0.0 ? p.crack : 0.017, cy = p.crack > 0.0 ? 0.0 : 0.006;
  std::string s;
  for (double r : kRadii)
    s += format(" contour %.17g %.17g %.17g %.17g", cx - r, cx + r, cy - r, cy + r);
  return s;
}

const char *kMinimize = "minimize 0 1e-8 20000 40000\n";

// strain energy minus the work of the applied forces, per unit thickness, with the
// displacement of each loaded node from its position before the load
double potential_energy(LAMMPS *lmp, const Plate &p)
{
  const double u = evaluate(lmp, "c_U") * p.h * p.h;
  const double work = evaluate(lmp, "v_work") * p.h * p.h;
  return u - work;
}
const char *kWork = R"(
fix y0 all store/state 0 y
variable b atom (y>0)*1.0-(y<0)*1.0
group loaded union top bottom
variable bu atom v_b*(y-f_y0)*%.17g
compute work loaded reduce sum v_bu
variable work equal c_work
thermo_style custom step pe c_U c_work
)";

/* ----------------------------------------------------------------------
   the discrete J of the doc page (seed eq. 3.18) written out here from the nodes alone,
   for states that have no other reference (dynamic runs) and for unequal volumes: bonds
   of HHB weight > 0 not crossing the pre-crack, W_i = 1/4 sum_j c w s^2 r0 V_j, du/dx1 the
   mean of the differences along x1 to the aligned nodes within 1.5 spacings (central
   differences on grids; the nonlocal gradient where there are fewer than two), the
   contour term by the trapezoidal rule with W fitted linearly (weights (1 - q)^2) to the
   nodes within the radius, the domain term -1/2 sum f.(g_i + g_j) V_i V_j / t over the
   bonds with one end strictly inside
------------------------------------------------------------------------- */

struct Node {
  double x0[2], u[2], v;    // reference position, displacement, volume
};
struct JBond {
  int i, j;
  double r0, w;    // reference length, HHB weight
};
struct JTerms {
  double j, contour, domain;
};
struct Rectangle {
  double xlo, xhi, ylo, yhi;
};

// the nodes of a LAMMPS instance; volumes from vol (by ID), all `v` if empty
std::vector<Node> nodes_of(LAMMPS *lmp, double v, const std::map<long, double> &vol = {})
{
  const auto x0 = pdtest::reference_positions(lmp);
  const auto x = pdtest::positions(lmp);
  std::vector<Node> out;
  for (const auto &kv : x0) {
    const auto &now = x.at(kv.first);
    out.push_back({{kv.second[0], kv.second[1]},
                   {now[0] - kv.second[0], now[1] - kv.second[1]},
                   vol.empty() ? v : vol.at(kv.first)});
  }
  return out;
}

// bonds of the constant-kernel HHB families (cell size from each node's volume and the
// thickness), less those crossing the pre-crack from (-1 mm, 0) to (crack, 0)
std::vector<JBond> bonds_of(const std::vector<Node> &n, double delta, double t, double crack)
{
  std::vector<JBond> out;
  for (size_t i = 0; i < n.size(); i++)
    for (size_t j = i + 1; j < n.size(); j++) {
      const double dx = n[j].x0[0] - n[i].x0[0], dy = n[j].x0[1] - n[i].x0[1];
      if (std::fabs(dx) > 2.0 * delta || std::fabs(dy) > 2.0 * delta) continue;
      const double r0 = std::sqrt(dx * dx + dy * dy);
      const double cell = 0.5 * (std::sqrt(n[i].v / t) + std::sqrt(n[j].v / t));
      const double w = pdtest::hhb_fraction(r0, delta, cell);
      if (!(w > 1.0e-12)) continue;
      const double yi = n[i].x0[1], yj = n[j].x0[1];
      if (crack > 0.0 && yi * yj < 0.0) {
        const double xc = n[i].x0[0] + yi / (yi - yj) * dx;    // where it meets y = 0
        if (xc >= -0.001 - 1e-12 && xc <= crack + 1e-12) continue;
      }
      out.push_back({(int) i, (int) j, r0, w});
    }
  return out;
}

// the fitted value at a point: weighted linear least squares v = a0 + a1 dx + a2 dy, a0
double fitted(const std::vector<Node> &n, const std::vector<double> &value, double px, double py,
              double radius)
{
  double a[3][4] = {{0}};
  for (size_t k = 0; k < n.size(); k++) {
    const double dx = n[k].x0[0] - px, dy = n[k].x0[1] - py;
    const double q = (dx * dx + dy * dy) / (radius * radius);
    if (q >= 1.0) continue;
    const double w = (1.0 - q) * (1.0 - q), b[3] = {1.0, dx, dy};
    for (int r = 0; r < 3; r++) {
      for (int c = 0; c < 3; c++) a[r][c] += w * b[r] * b[c];
      a[r][3] += w * b[r] * value[k];
    }
  }
  // Gaussian elimination (the normal matrix is positive definite)
  for (int c = 0; c < 3; c++)
    for (int r = c + 1; r < 3; r++) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < 4; k++) a[r][k] -= f * a[c][k];
    }
  double x[3];
  for (int r = 2; r >= 0; r--) {
    x[r] = a[r][3];
    for (int c = r + 1; c < 3; c++) x[r] -= a[r][c] * x[c];
    x[r] /= a[r][r];
  }
  return x[0];
}

std::vector<JTerms> discrete_j(const std::vector<Node> &n, const std::vector<JBond> &bonds,
                               const std::vector<Rectangle> &contours, double delta, double t,
                               double E)
{
  const double c0 = 9.0 * E / (pdtest::kPi * t * delta * delta * delta);    // plane stress
  double vmax = 0.0;
  for (const auto &k : n) vmax = std::max(vmax, k.v);
  const double spacing = std::sqrt(vmax / t), radius = 2.0 * spacing;
  // W, the differences along x, the moments of the nonlocal gradient
  const size_t N = n.size();
  std::vector<double> W(N, 0.0), d1(N, 0.0), d2(N, 0.0), nd(N, 0.0);
  std::vector<std::vector<double>> K(N, std::vector<double>(7, 0.0));
  for (const auto &b : bonds) {
    const Node &p = n[b.i], &q = n[b.j];
    const double xi[2] = {q.x0[0] - p.x0[0], q.x0[1] - p.x0[1]};
    const double du[2] = {q.u[0] - p.u[0], q.u[1] - p.u[1]};
    const double r = std::hypot(xi[0] + du[0], xi[1] + du[1]);
    const double s = (r - b.r0) / b.r0;
    W[b.i] += 0.25 * c0 * b.w * s * s * b.r0 * q.v;
    W[b.j] += 0.25 * c0 * b.w * s * s * b.r0 * p.v;
    if (std::fabs(xi[1]) <= 1e-6 * b.r0 && b.r0 <= 1.5 * spacing)
      for (int k : {b.i, b.j}) {
        d1[k] += du[0] / xi[0];
        d2[k] += du[1] / xi[0];
        nd[k] += 1.0;
      }
    const double m[7] = {xi[0] * xi[0], xi[0] * xi[1], xi[1] * xi[1], du[0] * xi[0],
                         du[0] * xi[1], du[1] * xi[0], du[1] * xi[1]};
    for (int k = 0; k < 7; k++) {
      K[b.i][k] += b.w * m[k] * q.v;
      K[b.j][k] += b.w * m[k] * p.v;
    }
  }
  std::vector<double> g1(N), g2(N);
  for (size_t k = 0; k < N; k++) {
    if (nd[k] > 1.5) {
      g1[k] = d1[k] / nd[k];
      g2[k] = d2[k] / nd[k];
    } else {
      // G e1 with G = B K^-1
      const double *q = K[k].data(), det = q[0] * q[2] - q[1] * q[1];
      const double e0 = q[2] / det, e1 = -q[1] / det;
      g1[k] = q[3] * e0 + q[4] * e1;
      g2[k] = q[5] * e0 + q[6] * e1;
    }
  }
  std::vector<JTerms> out;
  for (const auto &c : contours) {
    // right edge n1 = +1, left edge n1 = -1: points at most `spacing` apart, corners included
    double ct = 0.0;
    const double length = c.yhi - c.ylo;
    const int m = std::max(1, (int) std::ceil(length / spacing - 1e-9));
    for (int k = 0; k <= m; k++) {
      const double y = c.ylo + length * k / m, w = (k == 0 || k == m ? 0.5 : 1.0) * length / m;
      ct += w * (fitted(n, W, c.xhi, y, radius) - fitted(n, W, c.xlo, y, radius));
    }
    double dt = 0.0;
    auto inside = [&](const Node &k) {
      return k.x0[0] > c.xlo && k.x0[0] < c.xhi && k.x0[1] > c.ylo && k.x0[1] < c.yhi;
    };
    for (const auto &b : bonds) {
      if (inside(n[b.i]) == inside(n[b.j])) continue;
      const int in = inside(n[b.i]) ? b.i : b.j, out_ = in == b.i ? b.j : b.i;
      const Node &p = n[in], &q = n[out_];
      const double d[2] = {q.x0[0] + q.u[0] - p.x0[0] - p.u[0],
                           q.x0[1] + q.u[1] - p.x0[1] - p.u[1]};
      const double r = std::hypot(d[0], d[1]);
      const double fs = c0 * b.w * (r - b.r0) / (b.r0 * r);    // force density on in from out
      dt += -0.5 * p.v * q.v * fs * (d[0] * (g1[in] + g1[out_]) + d[1] * (g2[in] + g2[out_]));
    }
    out.push_back({ct + dt / t, ct, dt / t});
  }
  return out;
}

std::vector<Rectangle> rectangles(const Plate &p)
{
  const double cx = p.crack > 0.0 ? p.crack : 0.017, cy = p.crack > 0.0 ? 0.0 : 0.006;
  std::vector<Rectangle> out;
  for (double r : kRadii) out.push_back({cx - r, cx + r, cy - r, cy + r});
  return out;
}

// J of the compute against the discrete J written out here: largest difference of the
// three values of every contour, relative to the largest |term|
double against_discrete_j(LAMMPS *lmp, const std::string &id, const std::vector<Node> &n,
                          const std::vector<JBond> &bonds, const std::vector<Rectangle> &contours,
                          double delta, double t, std::vector<JTerms> *terms = nullptr)
{
  const auto ref = discrete_j(n, bonds, contours, delta, t, kE);
  double diff = 0.0, scale = 0.0;
  for (size_t k = 0; k < contours.size(); k++) {
    const double mine[3] = {ref[k].j, ref[k].contour, ref[k].domain};
    for (int q = 0; q < 3; q++) {
      const double theirs = pdtest::compute_vector(lmp, id, 3 * (int) k + q + 1);
      diff = std::max(diff, std::fabs(theirs - mine[q]));
      scale = std::max(scale, std::fabs(mine[q]));
    }
  }
  if (terms) *terms = ref;
  return diff / scale;
}

// the integral over [a[0], a[1]] of the quadratic through (a[k], j[k]), k = 0, 1, 2
double quadratic_integral(const double *a, const double *j, double lo, double hi)
{
  // Lagrange basis integrated by Simpson's rule (exact for quadratics)
  auto value = [&](double x) {
    double v = 0.0;
    for (int k = 0; k < 3; k++) {
      double l = 1.0;
      for (int q = 0; q < 3; q++)
        if (q != k) l *= (x - a[q]) / (a[k] - a[q]);
      v += j[k] * l;
    }
    return v;
  };
  return (hi - lo) / 6.0 * (value(lo) + 4.0 * value(0.5 * (lo + hi)) + value(hi));
}
}    // namespace

// an affine deformation has the same W everywhere and every node with a full family in
// equilibrium: both terms vanish to round-off
TEST(JIntegral, ZeroOnAnUncrackedPlateUnderAffineStrain)
{
  LAMMPS *lmp = pdtest::open_lammps();
  Plate p;
  p.crack = 0.0;
  run(lmp, sent(p) + "unfix up\nunfix down\ncompute J all pd/jintegral" + contours(p) +
               "\nrun 0\n"
               "variable ux atom 1.0e-3*x-2.0e-4*y\nvariable uy atom -3.0e-4*y+5.0e-4*x\n"
               "displace_atoms all move v_ux v_uy 0 units box\nrun 0\n");
  // the size of each term: W times the contour's height
  const double w = evaluate(lmp, "c_U") / (double) 3200;
  for (int k = 0; k < 3; k++) {
    const double size = w * 2.0 * kRadii[k];
    const double j = pdtest::compute_vector(lmp, "J", 3 * k + 1);
    const double ct = pdtest::compute_vector(lmp, "J", 3 * k + 2);
    const double dt = pdtest::compute_vector(lmp, "J", 3 * k + 3);
    report(format("contour %.0f: J = %.3g, contour term %.3g, domain term %.3g; W x height = %.4g",
                  k + 1, j, ct, dt, size));
    EXPECT_GT(size, 1.0);
    EXPECT_LT(std::fabs(ct), 1e-12 * size);
    EXPECT_LT(std::fabs(dt), 1e-12 * size);
    EXPECT_LT(std::fabs(j), 1e-12 * size);
  }
  pdtest::close_lammps(lmp);
}

// a static solution without a crack is not uniform near the loaded rows, but J around any
// closed contour is zero up to the minimizer's tolerance
TEST(JIntegral, ZeroWithoutACrackAfterMinimize)
{
  LAMMPS *lmp = pdtest::open_lammps();
  Plate p;
  p.crack = 0.0;
  run(lmp, sent(p) + "compute J all pd/jintegral" + contours(p) + "\n" + kMinimize);
  // the scale: the LEFM J of the cracked plate
  const double j_lefm = std::pow(pdfrac::k_single_edge_notch(kSigma, 0.016, p.width), 2) / kE;
  for (int k = 0; k < 3; k++) {
    const double j = pdtest::compute_vector(lmp, "J", 3 * k + 1);
    const double ct = pdtest::compute_vector(lmp, "J", 3 * k + 2);
    report(format("uncracked, contour %.0f: J = %.3g (contour term %.4g), %.2g of the cracked "
                  "plate's J",
                  k + 1, j, ct, std::fabs(j) / j_lefm));
    EXPECT_GT(std::fabs(ct), 0.01 * std::fabs(j)) << "the terms must not vanish one by one";
    EXPECT_LT(std::fabs(j), 2e-3 * j_lefm);
  }
  pdtest::close_lammps(lmp);
}

// Path independence, the model's own energy release rate, LEFM. Plates with cracks a = 16,
// 17 and 18 mm (one node column apart), minimized. The three contours agree to 0.053 %
// (a = 16 mm), 0.050 % and 0.045 %; bound 0.15 % (3x: the W fit near the corners and the
// minimizer, converged to ~2e-5 of J, keep it from being exact). -dPi/da over one column
// is the mean of G over that interval, and J(a) curves upwards (LEFM alone puts the mean
// of its ends 0.36 % above the mean over [16, 17] mm; measured 0.42 %), so the energy
// release over [16, 18] mm is compared with Simpson's rule through the three J(a) (exact
// for a cubic J(a)): measured 0.06 %, bound 0.2 %. LEFM K^2/E of the handbook (tall
// strip): J is 7.51 % above it at delta = 3 mm, m = 3, the model's nonlocal error, which
// shrinks with delta (doc/j_integral_study.rst: +10.7, +4.4, +1.5, +0.1 % for delta = 6
// ... 0.75 mm on a taller plate); bound 7.0-8.0 %: J is static and deterministic, so the
// band only keeps a 1 % change of the model's stiffness (J ~ 1/E) from passing.
TEST(JIntegral, PathIndependentAndEqualToTheEnergyReleaseRate)
{
  Plate p;
  double a[3], j_mean[3] = {0, 0, 0}, pi[3] = {0, 0, 0};
  for (int step = 0; step < 3; step++) {
    LAMMPS *lmp = pdtest::open_lammps();
    p.crack = 0.016 + step * p.h;
    a[step] = p.crack;
    run(lmp, sent(p) + format(kWork, kSigma / p.h) + "compute J all pd/jintegral" + contours(p) +
                 "\n" + kMinimize);
    double jmin = 1e300, jmax = -1e300;
    for (int k = 0; k < 3; k++) {
      const double j = pdtest::compute_vector(lmp, "J", 3 * k + 1);
      jmin = std::min(jmin, j);
      jmax = std::max(jmax, j);
      j_mean[step] += j / 3.0;
      report(format("a = %.4g mm, contour %.0f: J = %.5g J/m^2 (contour %.4g, domain %.4g)",
                    p.crack * 1e3, k + 1, j, pdtest::compute_vector(lmp, "J", 3 * k + 2),
                    pdtest::compute_vector(lmp, "J", 3 * k + 3)));
    }
    report(format("a = %.4g mm: contours within %.3g %%", p.crack * 1e3,
                  100.0 * (jmax - jmin) / jmin));
    EXPECT_GT(jmin, 0.0);
    EXPECT_LT((jmax - jmin) / jmin, 1.5e-3) << "path independence";
    pi[step] = potential_energy(lmp, p);
    pdtest::close_lammps(lmp);
  }
  for (int k = 0; k < 2; k++)
    report(format(
        "[%.4g, %.4g] mm: -dPi/da = %.5g J/m^2, mean J of the ends %.5g (%+.3g %%)", a[k] * 1e3,
        a[k + 1] * 1e3, -(pi[k + 1] - pi[k]) / p.h, 0.5 * (j_mean[k] + j_mean[k + 1]),
        100.0 * (0.5 * (j_mean[k] + j_mean[k + 1]) / (-(pi[k + 1] - pi[k]) / p.h) - 1.0)));
  const double g = -(pi[2] - pi[0]) / (2.0 * p.h);
  const double simpson = (j_mean[0] + 4.0 * j_mean[1] + j_mean[2]) / 6.0;
  report(format("[16, 18] mm: -dPi/da = %.5g J/m^2, Simpson's rule of J %.5g (%+.3g %%)", g,
                simpson, 100.0 * (simpson / g - 1.0)));
  EXPECT_NEAR(simpson / g, 1.0, 2e-3);
  const double k_lefm = pdfrac::k_single_edge_notch(kSigma, 0.016, p.width);
  const double j_lefm = k_lefm * k_lefm / kE;
  report(format("LEFM K^2/E = %.5g J/m^2 at a = 16 mm; J = %.5g (%.3g %%) at delta = 3 mm, m = 3",
                j_lefm, j_mean[0], 100.0 * (j_mean[0] / j_lefm - 1.0)));
  EXPECT_GT(j_mean[0] / j_lefm - 1.0, 0.070);
  EXPECT_LT(j_mean[0] / j_lefm - 1.0, 0.080);
}

// J per unit thickness. A plate of thickness 0.01 (pair_style pd/bond thickness 0.01,
// node volumes h^2 x 0.01) has c ~ 1/t and V ~ t: the same force densities, the same W
// and the same static solution, and the J terms of a state do not depend on t (the domain
// term's c V_i V_j ~ t is divided by t). The minimized state of thickness 1 given to the
// plate of thickness 0.01: the same 9 values (measured 1.3e-15, the products c V rounded
// otherwise; bound 1e-10). Each plate minimized on its own: the minimizer stops elsewhere
// within its tolerance (measured 1.8e-5 of J; bound 1e-4).
TEST(JIntegral, SameJPerUnitThicknessAtAnyThickness)
{
  double values[3][9];
  std::map<long, std::vector<double>> state;
  for (int k = 0; k < 3; k++) {
    Plate p;
    p.thickness = k == 0 ? 1.0 : 0.01;
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, sent(p) + "compute J all pd/jintegral" + contours(p) + "\n");
    if (k < 2) {
      run(lmp, kMinimize);
      if (k == 0) state = pdtest::positions(lmp);
    } else {
      run(lmp, "run 0");
      auto *atom = lmp->atom;
      for (int i = 0; i < atom->nlocal; i++)
        for (int d = 0; d < 2; d++) atom->x[i][d] = state.at((long) atom->tag[i])[d];
      run(lmp, "run 0");
    }
    for (int q = 0; q < 9; q++) values[k][q] = pdtest::compute_vector(lmp, "J", q + 1);
    pdtest::close_lammps(lmp);
  }
  double same = 0.0, own = 0.0;
  for (int q = 0; q < 9; q++) {
    same = std::max(same, std::fabs(values[2][q] / values[0][q] - 1.0));
    own = std::max(own, std::fabs(values[1][q] / values[0][q] - 1.0));
  }
  report(format("thickness 0.01: J %.6g J/m^2 (contour %.5g, domain %.5g), thickness 1: %.6g "
                "(%.5g, %.5g)",
                values[2][0], values[2][1], values[2][2], values[0][0], values[0][1],
                values[0][2]) +
         format("; largest relative difference of the 9 values: same state %.3g, each "
                "minimized %.3g",
                same, own));
  EXPECT_LT(same, 1e-10);
  EXPECT_LT(own, 1e-4);
}

namespace {
// a SENT plate of nodes of unequal volumes: a tensor-product grid of 40 columns and 80
// rows, each of its own width (height) in 0.7 ... 1.3 h, the nodes at the cell centres,
// volume width x height (0.49 ... 1.69 h^2, the cells tile the plate); the loaded top and
// bottom rows and the row boundary y = 0 (the crack line) exact. Written as a data file.
struct GradedPlate {
  std::vector<double> xb, yb;    // column and row boundaries
  std::map<long, double> volume;
  std::string data;
};

GradedPlate graded_plate(double h)
{
  GradedPlate g;
  std::mt19937 random(20260704u);    // mt19937's output is the same everywhere
  auto size = [&]() { return h * (1.0 + 0.3 * (2.0 * ((random() + 0.5) / 4294967296.0) - 1.0)); };
  const int nx = 40, ny = 80;
  g.xb.push_back(0.0);
  for (int k = 0; k < nx; k++) g.xb.push_back(g.xb.back() + size());
  std::vector<double> height(ny);
  for (int l = 0; l < ny; l++) height[l] = (l == 0 || l == ny - 1) ? h : size();
  double y = 0.0;
  for (int l = 0; l < ny / 2; l++) y -= height[l];
  g.yb.push_back(y);
  for (int l = 0; l < ny; l++) g.yb.push_back(g.yb.back() + height[l]);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  long pid = (long) getpid();    // rank 0's, so that all ranks read the same file
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  g.data = "/tmp/pdfrac_test_jintegral_graded_" + std::to_string(pid) + ".data";
  std::ofstream out;
  if (rank == 0) out.open(g.data);
  out.precision(17);
  out << "PDFRAC graded plate\n\n"
      << nx * ny << " atoms\n1 atom types\n\n"
      << -h << " " << g.xb.back() + h << " xlo xhi\n"
      << g.yb.front() - h << " " << g.yb.back() + h << " ylo yhi\n-0.5 0.5 zlo zhi\n\n"
      << "Atoms # peri\n\n";
  long id = 0;
  for (int k = 0; k < nx; k++)
    for (int l = 0; l < ny; l++) {
      const double v = (g.xb[k + 1] - g.xb[k]) * (g.yb[l + 1] - g.yb[l]);
      g.volume[++id] = v;
      out << id << " 1 " << v << " 2440 " << 0.5 * (g.xb[k] + g.xb[k + 1]) << " "
          << 0.5 * (g.yb[l] + g.yb[l + 1]) << " 0\n";
    }
  out.close();
  MPI_Barrier(MPI_COMM_WORLD);
  return g;
}

// the graded plate with a crack to x = a, pulled by kSigma on its top and bottom rows
// (body force sigma / h on rows of height h), delta = 3 h
std::string graded_sent(const GradedPlate &g, double h, double a)
{
  std::string s = "units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map array\n";
  s += "read_data " + g.data + "\n";
  s += "pair_style pd/bond\n";
  s += format("pair_coeff * * %.17g 1.0e12 %.17g\n", kE, 3.0 * h);
  s += format("fix crack all pd/precrack segment -0.001 0 %.17g 0\n", a);
  s += format("region top block INF INF %.17g INF INF INF units box\n", g.yb[g.yb.size() - 2]);
  s += format("region bottom block INF INF INF %.17g INF INF units box\n", g.yb[1]);
  s += "group top region top\ngroup bottom region bottom\n";
  s += format("fix up top addforce 0 %.17g 0\n", kSigma / h);
  s += format("fix down bottom addforce 0 %.17g 0\n", -kSigma / h);
  s += "fix_modify up energy yes\nfix_modify down energy yes\n";
  s += "compute W all pd/energy/atom\nthermo_style custom step pe\nthermo 100000\nrun 0\n";
  // with unequal volumes pe = sum_i W_i is not the potential of the force densities (that
  // is sum_i V_i W_i): cg's line search stops far from equilibrium (fnorm 3 % of its start).
  // FIRE uses the forces only (damped dynamics at 0.8 of the stable step)
  s += "min_style fire\nmin_modify tmax 1.0\ntimestep $(0.8*f_PD_FAMILY[3])\n";
  return s;
}

// FIRE steps to equilibrium (J constant to 1e-7 from ~800 on), and 200 more to show it
const char *kRelax = "minimize 0 0 1000 100000\n";
const char *kRelaxMore = "minimize 0 0 200 100000\n";
}    // namespace

// Nodes of unequal volumes (0.49 ... 1.69 h^2, graded_plate), relaxed with FIRE. Every
// term of the three contours against the discrete J written out here, which takes each
// partner's volume (W_i from V_j, the domain term from V_i V_j) and each node's own cell
// (HHB, the default spacing and radius from the largest volume): measured 3e-13 of the
// largest term, bound 1e-10. And the physics: cracks to three consecutive column
// boundaries near 16 mm, the potential energy Pi = sum_i V_i (W_i - b_i . u_i) of each
// static solution, and the energy release over the two columns against the integral of
// the quadratic through the three mean J(a): measured +0.45 %, bound 1 %. The cells are
// random from node to node, so J depends more on the contour than on a grid: measured
// within 0.12, 0.39 and 1.32 %, bound 2 %.
TEST(JIntegral, UnequalVolumesAgainstTheDiscreteJAndTheEnergyReleaseRate)
{
  const double h = 0.001, delta = 3.0 * h;
  const GradedPlate g = graded_plate(h);
  size_t k0 = 0;
  for (size_t k = 0; k < g.xb.size(); k++)
    if (std::fabs(g.xb[k] - 0.016) < std::fabs(g.xb[k0] - 0.016)) k0 = k;
  double a[3], j_mean[3] = {0, 0, 0}, pi[3];
  for (int step = 0; step < 3; step++) {
    a[step] = g.xb[k0 + step];
    std::vector<Rectangle> rects;
    std::string cmd = "compute J all pd/jintegral";
    for (double r : kRadii) {
      rects.push_back({a[step] - r, a[step] + r, -r, r});
      cmd += format(" contour %.17g %.17g %.17g %.17g", a[step] - r, a[step] + r, -r, r);
    }
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, graded_sent(g, h, a[step]) + cmd + "\n" + kRelax);
    const double j_before = pdtest::compute_vector(lmp, "J", 1);
    run(lmp, kRelaxMore);
    const double settled = std::fabs(pdtest::compute_vector(lmp, "J", 1) / j_before - 1.0);
    EXPECT_LT(settled, 1e-5) << "not at equilibrium";
    const auto n = nodes_of(lmp, 0.0, g.volume);
    const auto bonds = bonds_of(n, delta, 1.0, a[step]);
    EXPECT_EQ((double) bonds.size(),
              evaluate(lmp, "f_PD_FAMILY[1]") - evaluate(lmp, "f_PD_FAMILY[2]"));
    std::vector<JTerms> terms;
    const double diff = against_discrete_j(lmp, "J", n, bonds, rects, delta, 1.0, &terms);
    double jmin = 1e300, jmax = -1e300;
    for (int k = 0; k < 3; k++) {
      const double j = pdtest::compute_vector(lmp, "J", 3 * k + 1);
      jmin = std::min(jmin, j);
      jmax = std::max(jmax, j);
      j_mean[step] += j / 3.0;
      report(format("unequal volumes, a = %.5g mm, contour %.0f: J = %.5g J/m^2 (contour %.4g, "
                    "domain %.4g)",
                    a[step] * 1e3, k + 1, j, pdtest::compute_vector(lmp, "J", 3 * k + 2),
                    pdtest::compute_vector(lmp, "J", 3 * k + 3)));
    }
    report(format("unequal volumes, a = %.5g mm: contours within %.3g %%; against the discrete J "
                  "%.3g; J changed by %.2g in the last 200 steps",
                  a[step] * 1e3, 100.0 * (jmax - jmin) / jmin, diff, settled));
    EXPECT_LT(diff, 1e-10);
    EXPECT_LT((jmax - jmin) / jmin, 0.02) << "path independence";
    // Pi per unit thickness from the nodes: W of compute pd/energy/atom, V, u
    const auto w = pdtest::per_atom_compute(lmp, "W");
    const auto x0 = pdtest::reference_positions(lmp), x = pdtest::positions(lmp);
    double p = 0.0;
    for (const auto &kv : w) {
      const double v = g.volume.at(kv.first), y0 = x0.at(kv.first)[1];
      const double uy = x.at(kv.first)[1] - y0;
      p += v * kv.second;
      if (y0 > g.yb[g.yb.size() - 2]) p -= v * kSigma / h * uy;
      if (y0 < g.yb[1]) p += v * kSigma / h * uy;
    }
    pi[step] = p;
    pdtest::close_lammps(lmp);
  }
  const double release = -(pi[2] - pi[0]) / (a[2] - a[0]);
  const double quad = quadratic_integral(a, j_mean, a[0], a[2]) / (a[2] - a[0]);
  report(format("unequal volumes, [%.5g, %.5g] mm: -dPi/da = %.5g J/m^2, J of the quadratic %.5g "
                "(%+.3g %%)",
                a[0] * 1e3, a[2] * 1e3, release, quad, 100.0 * (quad / release - 1.0)));
  EXPECT_NEAR(quad / release, 1.0, 0.01);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::remove(g.data.c_str());
}

// the nonlocal (least-squares) gradient, for irregular node sets, gives the J of the
// central differences on a grid (measured 0.03 to 0.11 %: the two are different O(h^2)
// estimates; bound 0.3 %)
TEST(JIntegral, NonlocalGradientAgreesWithCentralDifferences)
{
  LAMMPS *lmp = pdtest::open_lammps();
  Plate p;
  run(lmp, sent(p) + "compute Jc all pd/jintegral" + contours(p) +
               "\ncompute Jn all pd/jintegral gradient nonlocal" + contours(p) + "\n" + kMinimize);
  for (int k = 0; k < 3; k++) {
    const double jc = pdtest::compute_vector(lmp, "Jc", 3 * k + 1);
    const double jn = pdtest::compute_vector(lmp, "Jn", 3 * k + 1);
    report(format("contour %.0f: J central %.5g, nonlocal %.5g", k + 1, jc, jn));
    EXPECT_NEAR(jn / jc, 1.0, 3e-3);
    // the contour term does not depend on the gradient
    EXPECT_DOUBLE_EQ(pdtest::compute_vector(lmp, "Jc", 3 * k + 2),
                     pdtest::compute_vector(lmp, "Jn", 3 * k + 2));
  }
  pdtest::close_lammps(lmp);
}

// nodes off the grid (each moved by up to 0.2 spacings before the bonds are built): no
// central differences, the nonlocal gradient everywhere; J stays path independent (measured
// 0.21 %, bound 0.6 %) and close to the grid's (2.7 % below it: the moved nodes are another
// discretisation, whose bonds and cells differ; bound 5 %)
TEST(JIntegral, IrregularNodesUseTheNonlocalGradient)
{
  Plate p;
  double j_grid = 0.0;
  {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, sent(p) + "compute J all pd/jintegral" + contours(p) + "\n" + kMinimize);
    j_grid = pdtest::compute_vector(lmp, "J", 1);
    pdtest::close_lammps(lmp);
  }
  LAMMPS *lmp = pdtest::open_lammps();
  std::string s = sent(p);
  const std::string mark = "pair_style pd/bond";
  s.insert(s.find(mark), "displace_atoms all random 0.0002 0.0002 0 4821 units box\n");
  run(lmp, s + "compute J all pd/jintegral" + contours(p) +
               "\ncompute Jn all pd/jintegral gradient nonlocal" + contours(p) + "\n" + kMinimize);
  double jmin = 1e300, jmax = -1e300;
  for (int k = 0; k < 3; k++) {
    const double j = pdtest::compute_vector(lmp, "J", 3 * k + 1);
    report(format("irregular nodes, contour %.0f: J = %.5g J/m^2 (grid: %.5g)", k + 1, j, j_grid));
    jmin = std::min(jmin, j);
    jmax = std::max(jmax, j);
    // no node has both x1 neighbours on a line: auto is the nonlocal gradient
    EXPECT_DOUBLE_EQ(j, pdtest::compute_vector(lmp, "Jn", 3 * k + 1));
  }
  EXPECT_LT((jmax - jmin) / jmin, 6e-3);
  EXPECT_NEAR(jmin / j_grid, 1.0, 0.05);
  pdtest::close_lammps(lmp);
}

// During a dynamic run the compute follows the state: on thermo steps and between runs the
// same value for the same state, and every term of the three contours that of the discrete
// J written out here from the nodes (measured 1e-13 of the largest term; bound 1e-10), as
// the load wave reaches the crack (J grows from 0 to above the static 3.32 J/m^2: no
// kinetic terms, an overshoot of the static value)
TEST(JIntegral, FollowsADynamicRun)
{
  LAMMPS *lmp = pdtest::open_lammps();
  Plate p;
  run(lmp, sent(p) + "compute J all pd/jintegral" + contours(p) +
               "\nfix nve all nve\ntimestep 5.0e-8\nvariable j equal c_J[1]\n"
               "fix jt all ave/time 100 1 100 v_j\nthermo_style custom step c_J[1]\n");
  std::vector<JBond> bonds;
  double last = 0.0;
  for (int k = 0; k < 4; k++) {
    run(lmp, "run 100");
    const double during = evaluate(lmp, "f_jt");
    const double after = pdtest::compute_vector(lmp, "J", 1);
    const auto n = nodes_of(lmp, p.h * p.h);
    if (bonds.empty()) bonds = bonds_of(n, p.m * p.h, 1.0, p.crack);
    std::vector<JTerms> ref;
    const double diff = against_discrete_j(lmp, "J", n, bonds, rectangles(p), p.m * p.h, 1.0, &ref);
    report(format("t = %.3g us: J = %.4g J/m^2 (discrete J here %.4g, contour %.4g, domain %.4g); "
                  "largest difference of the 9 values %.2g",
                  evaluate(lmp, "time") * 1e6, after, ref[0].j, ref[0].contour, ref[0].domain,
                  diff));
    EXPECT_TRUE(std::isfinite(after));
    EXPECT_DOUBLE_EQ(during, after);
    EXPECT_LT(diff, 1e-10);
    if (k > 0) EXPECT_GT(after, last);
    last = after;
  }
  EXPECT_EQ((double) bonds.size(),
            evaluate(lmp, "f_PD_FAMILY[1]") - evaluate(lmp, "f_PD_FAMILY[2]"));
  EXPECT_GT(last, 3.32);
  pdtest::close_lammps(lmp);
}

namespace {
// The SENT plate of sent() (40 x 80 mm, crack a = 16 mm) as a pd/graded set: cells of 2 mm
// (delta 6 mm) and zones of level 1 (1 mm, delta 3 mm, the nodes of the uniform plate there)
// from the left edge to x = 32 mm, |y| < 16 mm, and along the right edge, x > 36 mm (a coarse
// free edge, whose soft layer is one coarse horizon deep, would raise J by 0.7 %): 1808 nodes
// against 3200. pair_coeff's horizon is only the reference of the micromodulus of each bond;
// the coarsest, as pd/bond's family check compares it with every node's spacing. Relaxed by
// FIRE (unequal volumes), the uniform plate by cg.
std::string graded_tip_plate()
{
  std::string s = "units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map array\n";
  s += "region box block 0 0.04 -0.04 0.04 -0.001 0.001 units box\ncreate_box 1 box\n";
  s += "pd/graded 1 0.002 m 3 density 2440 region box zone 1 EDGE 0.032 -0.016 0.016 zone 1 "
       "0.036 EDGE EDGE EDGE\n";
  s += format("pair_style pd/bond model plane/stress thickness 1\npair_coeff * * %.17g 1.0e12 "
              "0.006\n",
              kE);
  s += "fix crack all pd/precrack segment -0.001 0 0.016 0\n";
  s += "region top block INF INF 0.038 INF INF INF units box\n";
  s += "region bottom block INF INF INF -0.038 INF INF units box\n";
  s += "group top region top\ngroup bottom region bottom\n";
  s += format("fix up top addforce 0 %.17g 0\n", kSigma / 0.002);
  s += format("fix down bottom addforce 0 %.17g 0\n", -kSigma / 0.002);
  s += "fix_modify up energy yes\nfix_modify down energy yes\n";
  s += "thermo_style custom step pe\nthermo 100000\n";
  return s;
}
// two squares of half-sizes 4 and 5 mm around the tip: the fine zone holds each with the
// 10 mm (radius 2 mm + 2 x (delta 3 mm + dx 1 mm)) that the compute asks of a graded set
const char *kTipContours = " contour 0.012 0.020 -0.004 0.004 contour 0.011 0.021 -0.005 0.005";
}    // namespace

// A graded set whose fine zone holds the contours gives the J of the uniform plate of the
// fine spacing: the compute takes the fit radius, the point spacing and the central
// differences from the nodes of the contour's level. Measured +0.063 % on both contours;
// bound 0.3 % (with the spacing of the largest node volume instead, a radius of 4 mm and
// differences over the whole horizon, the two contours were 1.17 % and 0.71 % low). A
// contour across the change of resolution, closer to it than the nodes of its J reach, or
// around a region of another resolution is an ERROR naming the contour.
TEST(JIntegral, GradedSetGivesTheJOfTheUniformPlate)
{
  Plate p;
  double j_uniform[2];
  {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, sent(p) + "compute J all pd/jintegral" + kTipContours + "\n" + kMinimize);
    for (int k = 0; k < 2; k++) j_uniform[k] = pdtest::compute_vector(lmp, "J", 3 * k + 1);
    pdtest::close_lammps(lmp);
  }
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, graded_tip_plate() + "compute J all pd/jintegral" + kTipContours + "\nrun 0\n" +
               "min_style fire\nmin_modify tmax 1.0\ntimestep $(0.8*f_PD_FAMILY[3])\n"
               "minimize 0 0 1500 100000\n");
  EXPECT_EQ(evaluate(lmp, "count(all)"), 1808.0);
  const double j_before = pdtest::compute_vector(lmp, "J", 1);
  run(lmp, "minimize 0 0 300 100000\n");
  EXPECT_LT(std::fabs(pdtest::compute_vector(lmp, "J", 1) / j_before - 1.0), 1e-6)
      << "not at equilibrium";
  for (int k = 0; k < 2; k++) {
    const double j = pdtest::compute_vector(lmp, "J", 3 * k + 1);
    report(format("graded set, contour %.0f: J = %.6g J/m^2, uniform plate %.6g (%+.3g %%)", k + 1,
                  j, j_uniform[k], 100.0 * (j / j_uniform[k] - 1.0)));
    EXPECT_NEAR(j / j_uniform[k], 1.0, 3e-3);
  }
  struct Case {
    const char *commands, *expected, *also;
  };
  const Case cases[] = {
      // across x = 32 mm, where the 1 mm cells meet the 2 mm ones
      {"compute Jx all pd/jintegral contour 0.010 0.034 -0.010 0.010\nrun 0",
       "contour 1 (0.01 0.034 -0.01 0.01) crosses a change of resolution", "from 0.003 to 0.006"},
      // in the fine zone, 9 mm from the nearest coarse node (10 needed)
      {"compute Jx all pd/jintegral contour 0.011 0.021 -0.005 0.005 contour 0.012 0.024 "
       "-0.006 0.006\nrun 0",
       "contour 2 (0.012 0.024 -0.006 0.006) of horizon", "from a node of horizon"},
  };
  for (const auto &c : cases) {
    const std::string msg = error_of(lmp, c.commands);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.commands << " -> " << msg;
    EXPECT_NE(msg.find(c.also), std::string::npos) << c.commands << " -> " << msg;
    error_of(lmp, "uncompute Jx");
  }
  pdtest::close_lammps(lmp);

  // a contour in the coarse nodes around a fine island: a change of resolution inside it
  lmp = pdtest::open_lammps();
  run(lmp, "units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map array\n"
           "region box block 0 0.04 -0.04 0.04 -0.001 0.001 units box\ncreate_box 1 box\n"
           "pd/graded 1 0.002 m 3 density 2440 region box zone 1 0.016 0.024 -0.004 0.004\n"
           "pair_style pd/bond\npair_coeff * * 72e9 1.0e12 0.006\n");
  const std::string msg =
      error_of(lmp, "compute Jx all pd/jintegral contour 0.008 0.032 -0.012 0.012\nrun 0");
  EXPECT_NE(msg.find("contour 1 (0.008 0.032 -0.012 0.012) of horizon 0.006 holds nodes of "
                     "horizon 0.003"),
            std::string::npos)
      << msg;
  pdtest::close_lammps(lmp);
}

TEST(JIntegral, BadInputIsAnError)
{
  LAMMPS *lmp = pdtest::open_lammps();
  Plate p;
  run(lmp, sent(p));
  struct Case {
    const char *commands, *expected;
  };
  const Case cases[] = {
      {"compute J all pd/jintegral", "at least one 'contour"},
      {"compute J all pd/jintegral contour 0.01 0.005 -0.01 0.01", "xlo < xhi"},
      {"compute J all pd/jintegral contour 0.01 0.02 -0.01", "'contour' needs 4"},
      {"compute J all pd/jintegral contour 0.01 0.02 -0.01 0.01 direction z", "x, -x, y or -y"},
      {"compute J all pd/jintegral contour 0.01 0.02 -0.01 0.01 spacing -1", "spacing must be > 0"},
      {"compute J all pd/jintegral contour 0.01 0.02 -0.01 0.01 gradient exact",
       "auto, central or nonlocal"},
      {"compute J all pd/jintegral contour 0.01 0.02 -0.01 0.01 cutoff 1", "unknown keyword"},
      {"compute J all pd/jintegral contour 0.01 0.05 -0.01 0.01\nrun 0", "not inside the body"},
      {"compute J all pd/jintegral contour 0.001 0.03 -0.01 0.01\nrun 0",
       "closer than the horizon"},
  };
  for (const auto &c : cases) {
    const std::string msg = error_of(lmp, c.commands);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.commands << " -> " << msg;
    error_of(lmp, "uncompute J");
  }
  pdtest::close_lammps(lmp);

  // 3D, a pair style without bonds, a periodic body
  lmp = pdtest::open_lammps();
  EXPECT_NE(error_of(lmp, "units si\ndimension 3\nregion b block 0 1 0 1 0 1\n"
                          "create_box 1 b\ncompute J all pd/jintegral contour 0 1 0 1")
                .find("2D bodies only"),
            std::string::npos);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  run(lmp, "units si\ndimension 2\nboundary p s p\natom_style peri\natom_modify map array\n"
           "lattice sq 0.001\n"
           "region b block 0 40 0 40 -0.5 0.5\ncreate_box 1 b\ncreate_atoms 1 region b\n"
           "set group all volume 1e-6\nset group all density 2440\n"
           "pair_style peri/pmb\npair_coeff * * 1e20 0.003 0.0005 0.25\n"
           "compute J all pd/jintegral contour 0.01 0.03 0.01 0.03\n");
  EXPECT_NE(error_of(lmp, "run 0").find("requires pair_style pd/bond"), std::string::npos);
  run(lmp, "pair_style pd/bond\npair_coeff * * 72e9 3.8 0.003");
  EXPECT_NE(error_of(lmp, "run 0").find("not periodic"), std::string::npos);
  pdtest::close_lammps(lmp);
}
