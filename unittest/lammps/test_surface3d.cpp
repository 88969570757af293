/* pair pd/bond surface energy in 3D: a free block of simple cubic nodes under an affine
   strain, node by node against a lattice sum written here (HHB weights, the 3D continuum
   target 4 pi c delta^4 M3, the mean of the two nodes' factors, the exact stretch), the
   bulk against the classical energy of the bond-based solid (nu = 1/4), and the corner,
   edge and face nodes with and without the correction (the 2D counterpart is
   SurfaceCorrection.EnergyMethodEvensOutTheSkinEffect in test_pair_features.cpp). */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::format;
using pdtest::hhb_fraction;
using pdtest::kPi;
using pdtest::report;
using pdtest::run;

namespace {

constexpr double kDx = 1.0e-3, kE = 72.0e9;
constexpr int kM = 3;     // delta = 3 dx
constexpr int kN = 14;    // nodes per edge: 2 x 2 x 2 nodes at least 2 delta deep

using Index = std::array<int, 3>;
using Strain = std::array<std::array<double, 3>, 3>;

// 3D constant kernel written out: W = (1/4) int c |xi| eps^2 dV = pi c delta^4 eps^2 / 4
// against the classical 9/2 k eps^2 = 3 E eps^2 (k = E / (3 (1 - 2 nu)), nu = 1/4)
double c0_3d(double E, double delta)
{
  return 12.0 * E / (kPi * std::pow(delta, 4));
}

// classical energy density 1/2 e:C:e of the isotropic solid with lambda = mu = 2E/5
double classical(const Strain &e, double E)
{
  const double mu = 0.4 * E, lambda = 0.4 * E;
  double tr = 0.0, ee = 0.0;
  for (int a = 0; a < 3; a++) {
    tr += e[a][a];
    for (int b = 0; b < 3; b++) ee += e[a][b] * e[a][b];
  }
  return mu * ee + 0.5 * lambda * tr * tr;
}

Strain scaled(const Strain &e, double f)
{
  Strain out = e;
  for (auto &row : out)
    for (double &v : row) v *= f;
  return out;
}

const Strain kIsotropic = {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
// a general strain: every component set, symmetric (no rotation)
const Strain kGeneral = {{{1.0, 0.3, -0.2}, {0.3, -0.5, 0.4}, {-0.2, 0.4, 0.7}}};
// the two deviatoric families of a cubic lattice: shear and normal
const Strain kShear = {{{0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}};
const Strain kNormal = {{{1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, 0.0}}};

// W per node (compute pd/energy/atom) of the free block under u = e (x - centre), the
// families built unstrained, keyed by grid index
std::map<Index, double> block_energy(const char *surface, const Strain &e)
{
  const double c = 0.5 * kN * kDx;
  LAMMPS *lmp = pdtest::open_lammps();
  std::string s = "units si\ndimension 3\nboundary s s s\natom_style peri\natom_modify map array\n";
  s += format("lattice sc %.17g origin 0.5 0.5 0.5\n", kDx);
  s += format("region box block 0 %g 0 %g 0 %g\n", kN, kN, kN);
  s += "create_box 1 box\ncreate_atoms 1 box\n";
  s += format("set group all volume %.17g\nset group all density 2440\n", kDx * kDx * kDx);
  s += std::string("pair_style pd/bond kernel constant volume hhb surface ") + surface + "\n";
  s += format("pair_coeff * * %.17g 3.8 %.17g\n", kE, kM * kDx);
  s += "compute w all pd/energy/atom\nrun 0\n";
  // displace_atoms moves x before it evaluates the y variable: positions from before
  s += "fix ref all store/state 0 x y z\n";
  const char *axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; a++)
    s += std::string("variable u") + axis[a] + " atom " +
         format("(%.17g)*(f_ref[1]-%.17g)+(%.17g)*(f_ref[2]-%.17g)+(%.17g)*(f_ref[3]-%.17g)\n",
                e[a][0], c, e[a][1], c, e[a][2], c);
  s += "displace_atoms all move v_ux v_uy v_uz units box\nrun 0\n";
  run(lmp, s);
  const auto w = pdtest::per_atom_compute(lmp, "w");
  const auto x0 = pdtest::reference_positions(lmp);
  pdtest::close_lammps(lmp);
  std::map<Index, double> out;
  for (const auto &kv : x0) {
    Index k;
    for (int a = 0; a < 3; a++) k[a] = (int) std::floor(kv.second[a] / kDx);
    out[k] = w.at(kv.first);
  }
  return out;
}

// the same block done here: bonds of HHB weight > 0 between grid nodes, m_i = sum_j c w
// |xi| V_j, factor f_i = m_ref / m_i with the continuum m_ref = 4 pi c delta^4 M3 (M3 =
// 1/4) (or 1 without the correction), bond factor (f_i + f_j) / 2, W_i = 1/4 sum_j c w f
// s^2 |xi| V_j with the exact stretch s = |(I + e) xi| / |xi| - 1 (linear: s = n.e.n)
std::map<Index, double> lattice_energy(bool corrected, const Strain &e, bool linear = false)
{
  const double dx = kDx, delta = kM * dx, c = c0_3d(kE, delta), v = dx * dx * dx;
  struct Offset {
    int i, j, k;
    double stiffness, s;
  };
  std::vector<Offset> offsets;
  for (int i = -kM - 1; i <= kM + 1; i++)
    for (int j = -kM - 1; j <= kM + 1; j++)
      for (int k = -kM - 1; k <= kM + 1; k++) {
        if (!i && !j && !k) continue;
        const double xi[3] = {i * dx, j * dx, k * dx};
        const double r = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
        const double w = hhb_fraction(r, delta, dx);
        if (!(w > 1.0e-12)) continue;
        double y[3], nen = 0.0;
        for (int a = 0; a < 3; a++) {
          y[a] = xi[a];
          for (int b = 0; b < 3; b++) {
            y[a] += e[a][b] * xi[b];
            nen += xi[a] * e[a][b] * xi[b] / (r * r);
          }
        }
        const double s =
            linear ? nen : std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) / r - 1.0;
        offsets.push_back({i, j, k, c * w * r * v, s});
      }
  auto inside = [](int i, int j, int k) {
    return i >= 0 && i < kN && j >= 0 && j < kN && k >= 0 && k < kN;
  };
  const double mref = 4.0 * kPi * c * std::pow(delta, 4) * 0.25;
  std::vector<double> f(kN * kN * kN, 1.0);
  auto at = [](int i, int j, int k) { return (i * kN + j) * kN + k; };
  if (corrected)
    for (int i = 0; i < kN; i++)
      for (int j = 0; j < kN; j++)
        for (int k = 0; k < kN; k++) {
          double sum = 0.0;
          for (const auto &o : offsets)
            if (inside(i + o.i, j + o.j, k + o.k)) sum += o.stiffness;
          f[at(i, j, k)] = mref / sum;
        }
  std::map<Index, double> out;
  for (int i = 0; i < kN; i++)
    for (int j = 0; j < kN; j++)
      for (int k = 0; k < kN; k++) {
        double w = 0.0;
        for (const auto &o : offsets)
          if (inside(i + o.i, j + o.j, k + o.k))
            w += 0.25 * o.stiffness * o.s * o.s * 0.5 *
                 (f[at(i, j, k)] + f[at(i + o.i, j + o.j, k + o.k)]);
        out[{i, j, k}] = w;
      }
  return out;
}

// nodes whose whole family has full families itself: at least 2 m spacings from every face
bool deep(const Index &k)
{
  for (int a = 0; a < 3; a++)
    if (std::min(k[a], kN - 1 - k[a]) < 2 * kM) return false;
  return true;
}

struct Summary {
  double bulk = 0.0, bulk_spread = 0.0, corner = 0.0, edge = 0.0, face = 0.0;
  double min = 1e300, max = 0.0;
};

// W / w_ref: the deep interior (mean and spread), a corner, the middle of an edge and
// of a face, and the extremes
Summary summarize(const std::map<Index, double> &w, double w_ref)
{
  Summary out;
  double sum = 0.0;
  int count = 0;
  for (const auto &kv : w) {
    const double r = kv.second / w_ref;
    out.min = std::min(out.min, r);
    out.max = std::max(out.max, r);
    if (deep(kv.first)) {
      sum += r;
      count++;
    }
  }
  EXPECT_EQ(count, 8);
  out.bulk = sum / count;
  for (const auto &kv : w)
    if (deep(kv.first))
      out.bulk_spread = std::max(out.bulk_spread, std::fabs(kv.second / w_ref - out.bulk));
  out.corner = w.at({0, 0, 0}) / w_ref;
  out.edge = w.at({0, 0, kN / 2}) / w_ref;
  out.face = w.at({0, kN / 2, kN / 2}) / w_ref;
  return out;
}

// largest |a - b| / scale over the nodes
double worst(const std::map<Index, double> &a, const std::map<Index, double> &b, double scale)
{
  EXPECT_EQ(a.size(), b.size());
  double out = 0.0;
  for (const auto &kv : b) out = std::max(out, std::fabs(a.at(kv.first) - kv.second) / scale);
  return out;
}

}    // namespace

// isotropic strain: every bond has s = eps, so W_i = eps^2 m_i / 4 and the corrected bulk
// is the classical 3 E eps^2 to round-off. Without the correction the bulk has the HHB
// discretisation error of the 3D lattice at m = 3 (1.0622, lattice sum here) and the
// corner, edge and face nodes miss about 7/8, 3/4 and 1/2 of their horizon. Measured:
// none: corner 0.2310, edge 0.3877, face 0.6444; energy: corner 0.7342, edge 0.8105, face
// 0.8984, max 1.2198 (a full family next to stiffened surface bonds); the mean-of-factors
// rule does not
// make boundary nodes exact, so those bands are the measured values +-0.01 and the node
// by node check against the lattice sum is the tight one (same sums in another order).
TEST(Surface3D, EnergyMethodOnAFreeBlockUnderIsotropicStrain)
{
  const double eps = 1.0e-4;
  const Strain e = scaled(kIsotropic, eps);
  const double wc = 3.0 * kE * eps * eps;
  EXPECT_NEAR(classical(e, kE) / wc, 1.0, 1e-14);
  const auto plain = block_energy("none", e), fixed = block_energy("energy", e);
  const Summary p = summarize(plain, wc), f = summarize(fixed, wc);
  report(format("3D surface none  : bulk %.6f corner %.4f edge %.4f face %.4f min %.4f max %.4f",
                p.bulk, p.corner, p.edge, p.face, p.min, p.max));
  report(format("3D surface energy: bulk %.12f corner %.4f edge %.4f face %.4f min %.4f max %.4f",
                f.bulk, f.corner, f.edge, f.face, f.min, f.max));
  const double d_plain = worst(plain, lattice_energy(false, e), wc);
  const double d_fixed = worst(fixed, lattice_energy(true, e), wc);
  report(format("3D against the lattice sum: max |dW| / W_classical %.3g (none), %.3g (energy)",
                d_plain, d_fixed));
  EXPECT_LT(d_plain, 1e-9);
  EXPECT_LT(d_fixed, 1e-9);

  EXPECT_NEAR(p.bulk, 1.0622, 1e-4);
  EXPECT_LT(p.bulk_spread, 1e-9);
  EXPECT_NEAR(p.corner, 0.2310, 0.01);
  EXPECT_NEAR(p.edge, 0.3877, 0.01);
  EXPECT_NEAR(p.face, 0.6444, 0.01);
  EXPECT_NEAR(f.bulk, 1.0, 1e-9);
  EXPECT_LT(f.bulk_spread, 1e-9);
  EXPECT_NEAR(f.corner, 0.7342, 0.01);
  EXPECT_NEAR(f.edge, 0.8105, 0.01);
  EXPECT_NEAR(f.face, 0.8984, 0.01);
  EXPECT_LT(f.max, 1.2198 + 0.01);
  // the correction cuts the worst departure from the classical value to 0.35 of the
  // uncorrected one (corner); bound 0.6
  EXPECT_LT(std::max(1.0 - f.min, f.max - 1.0), 0.6 * (1.0 - p.min));
}

// a general affine strain: the corrected bulk node against the classical 1/2 e:C:e of the
// bond-based solid (lambda = mu, nu = 1/4). A simple cubic family is cubic, not isotropic:
// its shear and its normal deviatoric modes depart from the isotropic solid by factors the
// linearised lattice sum gives (measured 0.9886 and 1.0172 at m = 3), and any strain's
// ratio lies between them and 1 (the isotropic mode is exact). Node by node the pair
// equals the lattice sum with the exact stretch (1e-9).
TEST(Surface3D, BulkUnderAnAffineStrainIsTheClassicalEnergyUpToTheCubicLattice)
{
  const double eps = 1.0e-4;
  const Strain e = scaled(kGeneral, eps);
  const auto fixed = block_energy("energy", e);
  const auto lattice = lattice_energy(true, e);
  const double wc = classical(e, kE);
  const double d = worst(fixed, lattice, wc);
  // the cubic lattice's two deviatoric factors, from the linearised sum at a deep node
  const Index centre = {kN / 2, kN / 2, kN / 2};
  auto ratio = [&](const Strain &mode) {
    const Strain m = scaled(mode, eps);
    return lattice_energy(true, m, true).at(centre) / classical(m, kE);
  };
  const double shear = ratio(kShear), normal = ratio(kNormal);
  const Summary f = summarize(fixed, wc);
  report(format("3D affine strain: bulk W / W_classical %.6f (cubic lattice: shear %.4f, normal "
                "%.4f); against the lattice sum %.3g",
                f.bulk, shear, normal, d));
  EXPECT_LT(d, 1e-9);
  EXPECT_LT(f.bulk_spread, 1e-9);
  EXPECT_NEAR(shear, 0.9886, 1e-4);
  EXPECT_NEAR(normal, 1.0172, 1e-4);
  // the general strain: between the extremes (and within 1e-4 of the linear value)
  EXPECT_GT(f.bulk, std::min(shear, 1.0) - 1e-4);
  EXPECT_LT(f.bulk, std::max(normal, 1.0) + 1e-4);
  EXPECT_NEAR(f.bulk, ratio(kGeneral), 1e-3);
}
