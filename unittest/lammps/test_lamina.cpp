/* pair pd/bond lamina types (Hu, Ha & Bobaru 2012) through LAMMPS: homogeneous strains on
   periodic square grids give back E11, E22 and the forced G12 from the strain energy
   density, for m = 3..8 and fiber angles 0, 90, 45, 25 degrees, against the lamina's
   constants and a lattice sum written here; the fiber bonds per bulk
   node; the energy along the fibers for every angle; fiber and matrix bonds break at
   their own critical stretch; damage split by bond kind; per-region angles (fix
   pd/fiber); per-bond storage; restart; input errors and warnings. */

#include "lmp_fixture.h"

#include "core/damage_law.h"
#include "core/kernel.h"
#include "core/lamina.h"
#include "fix_pd_family.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "pair.h"
#include "pdfrac_compat.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::kPi;
using pdtest::run;

namespace {

// glass/epoxy (potentials/glass_epoxy.lamina)
constexpr double kE11 = 38.6e9, kE22 = 8.27e9, kGm = 200.0, kGf = 40.0e3;
constexpr double kDx = 1.0e-3;
constexpr double kStrain = 1.0e-5;

pdfrac::LaminaConstants constants(double delta)
{
  return pdfrac::lamina_constants(*pdfrac::find_kernel("conical"), kE11, kE22, kGm, kGf, delta,
                                  1.0);
}

struct Grid {
  int m;
  double phi, band;
  std::string extra_style = "";    // e.g. "storage bond"
};

int periodic_nodes(int m)
{
  return 2 * (m + 2) + 1;    // box longer than twice the largest bond
}

// a periodic (triclinic, for shear) square grid of one lamina type
std::string lamina_grid(const Grid &g)
{
  const int n = periodic_nodes(g.m);
  std::string c = "units si\ndimension 2\nboundary p p p\natom_style peri\natom_modify map array\n";
  c += format("lattice sq %g origin 0.5 0.5 0\n", kDx);
  c += format("region box prism 0 %g 0 %g -0.5 0.5 0 0 0\n", n, n);
  c += "create_box 1 box\ncreate_atoms 1 box\n";
  c += format("set group all volume %.17g\nset group all density 1800\n", kDx * kDx);
  c += "pair_style pd/bond " + g.extra_style + "\n";
  c += format("pair_coeff 1 1 lamina %.17g %.17g %.17g %.17g %.17g", kE11, kE22, kGm, kGf,
              g.m * kDx);
  // a band: the seed's fiber line and scaling factors (the lattice sums below); none: the
  // default scaling moments
  if (g.band > 0.0)
    c += format(" angle %.17g scaling seed band %.17g\n", g.phi, g.band);
  else
    c += format(" angle %.17g\n", g.phi);
  c += "thermo_style custom step pe\nrun 0\n";
  return c;
}

// energy density per node (thermo pe / nodes) under the homogeneous strain (e11, e22, g12)
// given in the material axes of fiber angle phi
double energy_density(LAMMPS *lmp, double phi_deg, double e11, double e22, double g12)
{
  const double c = std::cos(phi_deg * kPi / 180.0), s = std::sin(phi_deg * kPi / 180.0);
  const double h12 = 0.5 * g12;
  // lab strain = R eps R^T
  const double exx = c * c * e11 + s * s * e22 - 2.0 * c * s * h12;
  const double eyy = s * s * e11 + c * c * e22 + 2.0 * c * s * h12;
  const double exy = c * s * (e11 - e22) + (c * c - s * s) * h12;
  const double lx = evaluate(lmp, "lx"), ly = evaluate(lmp, "ly");
  // x' = (1 + exx) x + 2 exy y, y' = (1 + eyy) y: symmetric part eps, the rotation is of
  // second order in the energy
  run(lmp, format("change_box all x final 0 %.17g y final 0 %.17g xy final %.17g remap units box\n"
                  "run 0",
                  lx * (1.0 + exx), ly * (1.0 + eyy), 2.0 * exy * ly));
  const double w = evaluate(lmp, "pe") / evaluate(lmp, "count(all)");
  run(lmp,
      format("change_box all x final 0 %.17g y final 0 %.17g xy final 0 remap units box", lx, ly));
  return w;
}

struct Moduli {
  double q11, q22, q12, q66, e11, e22, g12;
};

Moduli measure(LAMMPS *lmp, double phi)
{
  const double e = kStrain;
  const double w1 = energy_density(lmp, phi, e, 0, 0), w2 = energy_density(lmp, phi, 0, e, 0);
  const double w3 = energy_density(lmp, phi, e, e, 0), w4 = energy_density(lmp, phi, 0, 0, e);
  Moduli q;
  q.q11 = 2.0 * w1 / (e * e);
  q.q22 = 2.0 * w2 / (e * e);
  q.q12 = (w3 - w1 - w2) / (e * e);
  q.q66 = 2.0 * w4 / (e * e);
  q.e11 = q.q11 - q.q12 * q.q12 / q.q22;
  q.e22 = q.q22 - q.q12 * q.q12 / q.q11;
  q.g12 = q.q66;
  return q;
}

struct Case {
  int m;
  double phi, band;
};

// The scaled bulk node of a periodic square grid written out here from the doc page, not
// from core/lamina.h: HHB weights w (cells of the spacing) times the conical shape
// 1 - r/delta; matrix bonds to every node of the horizon, weighted by 1 + beta cos 4 theta
// with beta such that the matrix has Q1111 = 3 Q1122 (isotropic, nu = 1/3), scaled so
// that sum K = 16 Q22 / 3 (W = (4/3) Q22 eps^2 under isotropic strain); fiber bonds to the
// nodes within band spacings of the fiber line, scaled so that sum K cos^4 = 2 (Q11 - Q22)
// (W = Qf eps^2 / 2 along the fibers); Q11 = E11 / (1 - r/9), Q22 = E22 / (1 - r/9),
// r = E22 / E11. Then C_abcd = 1/2 sum_j K_j n_a n_b n_c n_d (W = 1/2 eps : C : eps) in
// the material axes, with K_j = c w |xi| V_j of each bond.
Moduli lattice_moduli(int m, double phi_deg, double band)
{
  const double denom = 1.0 - kE22 / (9.0 * kE11);
  const double q11 = kE11 / denom, q22 = kE22 / denom;
  const double phi = phi_deg * kPi / 180.0, cp = std::cos(phi), sp = std::sin(phi);
  struct B {
    double w, r, c, s;    // weight, length (spacings), direction to x
    bool fiber;
  };
  std::vector<B> bonds;
  for (int k = -m - 1; k <= m + 1; ++k)
    for (int n = -m - 1; n <= m + 1; ++n) {
      if (!k && !n) continue;
      const double r = std::sqrt(double(k * k + n * n));
      const double w = pdtest::hhb_fraction(r, m, 1.0) * (r < m ? 1.0 - r / m : 0.0);
      if (!(w > 1e-12)) continue;
      const bool fiber = std::fabs(k * sp - n * cp) <= band * (1.0 + 1e-9);
      bonds.push_back({w, r, k / r, n / r, fiber});
    }
  // beta: sum w r (1 + beta cos 4 theta) (c^4 - 3 c^2 s^2) = 0
  double a = 0.0, b = 0.0;
  for (const auto &q : bonds) {
    const double g = std::pow(q.c, 4) - 3.0 * q.c * q.c * q.s * q.s;
    const double cos4 = std::cos(4.0 * std::atan2(q.s, q.c));
    a += q.w * q.r * g;
    b += q.w * q.r * g * cos4;
  }
  const double beta = -a / b;
  double sum_m = 0.0, sum_f = 0.0;
  for (const auto &q : bonds) {
    sum_m += q.w * q.r * (1.0 + beta * std::cos(4.0 * std::atan2(q.s, q.c)));
    if (q.fiber) sum_f += q.w * q.r * std::pow(q.c * cp + q.s * sp, 4);
  }
  Moduli out{0, 0, 0, 0, 0, 0, 0};
  for (const auto &q : bonds) {
    double k =
        16.0 * q22 / 3.0 * q.w * q.r * (1.0 + beta * std::cos(4.0 * std::atan2(q.s, q.c))) / sum_m;
    if (q.fiber) k += 2.0 * (q11 - q22) * q.w * q.r / sum_f;    // the fiber bond, also there
    const double n1 = q.c * cp + q.s * sp, n2 = -q.c * sp + q.s * cp;
    out.q11 += 0.5 * k * std::pow(n1, 4);
    out.q22 += 0.5 * k * std::pow(n2, 4);
    out.q12 += 0.5 * k * n1 * n1 * n2 * n2;
  }
  out.q66 = out.q12;    // bond-based: the Cauchy relation
  out.e11 = out.q11 - out.q12 * out.q12 / out.q22;
  out.e22 = out.q22 - out.q12 * out.q12 / out.q11;
  out.g12 = out.q66;
  return out;
}

std::string name_of(const ::testing::TestParamInfo<Case> &info)
{
  return "m" + std::to_string(info.param.m) + "_phi" + std::to_string((int) info.param.phi);
}

}    // namespace

/* ----------------------------------------------------------------------
   E11, E22, G12 from the strain energy density
------------------------------------------------------------------------- */

class LaminaModuli : public ::testing::TestWithParam<Case> {};

TEST_P(LaminaModuli, EnergyDensityGivesBackE11E22AndForcedG12)
{
  const Case k = GetParam();
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, lamina_grid({k.m, k.phi, k.band}));
  const Moduli q = measure(lmp, k.phi);
  pdtest::close_lammps(lmp);
  // the model's forced G12 = Q22 / 3 = 3 E11 E22 / (9 E11 - E22) (doc page)
  const double g12 = 3.0 * kE11 * kE22 / (9.0 * kE11 - kE22);
  const double de11 = q.e11 / kE11 - 1.0, de22 = q.e22 / kE22 - 1.0, dg12 = q.g12 / g12 - 1.0;
  // the lattice sum done here: the same numbers up to the finite strain 1e-5 of the
  // energies (measured 3.6e-7 ... 3e-6 of Q11; bound 1e-5)
  const Moduli d = lattice_moduli(k.m, k.phi, k.band);
  const double dq = std::max({std::fabs(q.q11 - d.q11), std::fabs(q.q22 - d.q22),
                              std::fabs(q.q12 - d.q12), std::fabs(q.q66 - d.q66)}) /
                    d.q11;
  pdtest::report(format("lamina m=%g phi=%g band=%g: E11 %+.4f%%  E22 %+.4f%%  G12 %+.4f%%", k.m,
                        k.phi, k.band, 100 * de11, 100 * de22, 100 * dg12) +
                 format("  nu12 %.4f; against the lattice sum here %.2g of Q11 (its G12 %+.4f%%)",
                        q.q12 / q.q22, dq, 100 * (d.g12 / g12 - 1.0)));
  EXPECT_LT(dq, 1e-5);
  if (k.phi == 25.0) {
    // the fiber bonds lie along (2, 1) (and, from m = 8, (7, 3)), 1.6 degrees off: their
    // shear stiffness Qf tan^2 1.6 deg = +0.82 % of G12, and E11, E22 -0.04 % (measured
    // -0.040 %, +0.821 ... +0.839 %); bounds 0.1 % and 1.0 %
    EXPECT_NEAR(de11, 0.0, 1e-3);
    EXPECT_NEAR(de22, 0.0, 1e-3);
    EXPECT_GT(dg12, 0.0);
    EXPECT_LT(dg12, 0.01);
  } else {
    // on the grid lines and the diagonal the isotropic matrix and the fiber scaling make
    // the bulk model exact: what remains is the finite strain 1e-5 (measured <= 0.0007 %;
    // bound 0.003 %)
    EXPECT_NEAR(de11, 0.0, 3e-5);
    EXPECT_NEAR(de22, 0.0, 3e-5);
    // the matrix bonds' 1 + beta cos 4 theta weights remove the square grid's cubic
    // anisotropy (without them G12 is 4.8 % off at m = 3)
    EXPECT_NEAR(dg12, 0.0, 3e-5);
  }
}

namespace {
std::vector<Case> moduli_cases()
{
  std::vector<Case> cases;
  for (int m = 3; m <= 8; ++m) {
    cases.push_back({m, 0.0, 0.5});
    cases.push_back({m, 90.0, 0.5});
    cases.push_back({m, 45.0, 0.5});
    // off the grid lines the fiber bonds must stay close to the line (doc page)
    cases.push_back({m, 25.0, 0.25});
  }
  return cases;
}
}    // namespace

INSTANTIATE_TEST_SUITE_P(SquareGrid, LaminaModuli, ::testing::ValuesIn(moduli_cases()), name_of);

// the seed's band of half a spacing at 25 degrees keeps bonds up to ~20 degrees off the
// fibers: their shear stiffness is far from G12, and the log says so
TEST(LaminaModuliWide, HalfSpacingBandOffAxisIsWarnedAbout)
{
  const std::string log = "test_lamina_band.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  run(lmp, lamina_grid({4, 25.0, 0.5}));
  const Moduli q = measure(lmp, 25.0);
  pdtest::close_lammps(lmp);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(log.c_str());
  const auto lc = constants(4 * kDx);
  pdtest::report(format("lamina m=4 phi=25 band=0.5: G12 %+.1f%%", 100 * (q.g12 / lc.g12 - 1.0)));
  EXPECT_GT(q.g12 / lc.g12 - 1.0, 0.2);
  EXPECT_NE(text.find("WARNING: Pair style pd/bond: lamina type 1 at fiber angle 25"),
            std::string::npos);
  EXPECT_NE(text.find("forces nu12 = 1/3 and G12 = Q22/3"), std::string::npos);
}

// along the fibers W = Q11 eps^2 / 2 whatever the angle to the grid (Q11 = E11 / (1 - r/9),
// doc page): the fiber scaling makes it exact on every grid, up to the finite strain 1e-5
// (measured within 3e-6; bound 2e-5)
TEST(LaminaFiberEnergy, IndependentOfTheFiberAngle)
{
  const double q11 = kE11 / (1.0 - kE22 / (9.0 * kE11));
  for (int m : {3, 5}) {
    double lo = 1e300, hi = 0.0;
    for (const Case k : {Case{m, 0.0, 0.5}, Case{m, 90.0, 0.5}, Case{m, 45.0, 0.5},
                         Case{m, 25.0, 0.25}, Case{m, 60.0, 0.25}}) {
      LAMMPS *lmp = pdtest::open_lammps();
      run(lmp, lamina_grid({k.m, k.phi, k.band}));
      const double w = energy_density(lmp, k.phi, kStrain, 0, 0);
      pdtest::close_lammps(lmp);
      const double ratio = w / (0.5 * q11 * kStrain * kStrain);
      pdtest::report(
          format("lamina m=%g phi=%g: W along fibers / (Q11 eps^2/2) = %.7f", m, k.phi, ratio));
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
      EXPECT_NEAR(ratio, 1.0, 2e-5) << "m=" << m << " phi=" << k.phi;
    }
    EXPECT_LT(hi - lo, 2e-5) << m;
  }
}

/* ----------------------------------------------------------------------
   fiber bonds per bulk node: bonds with the lamina minus the same grid without fibers
------------------------------------------------------------------------- */

namespace {
double fiber_bonds_per_node(int m, double phi)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, lamina_grid({m, phi, 0.5}));
  const double with = evaluate(lmp, "f_PD_FAMILY[1]"), nodes = evaluate(lmp, "count(all)");
  pdtest::close_lammps(lmp);
  // E11 = E22: no fiber stiffness, no fiber bonds, the same matrix bonds
  lmp = pdtest::open_lammps();
  std::string c = lamina_grid({m, phi, 0.5});
  const std::string from = format("lamina %.17g %.17g", kE11, kE22);
  c.replace(c.find(from), from.size(), format("lamina %.17g %.17g", kE22, kE22));
  run(lmp, c);
  const double without = evaluate(lmp, "f_PD_FAMILY[1]");
  pdtest::close_lammps(lmp);
  return 2.0 * (with - without) / nodes;    // each bond stored once, counted at both ends
}
}    // namespace

TEST(LaminaFiberBonds, CountPerBulkNodeAt0And45Degrees)
{
  for (int m = 3; m <= 8; ++m) {
    // conical: the node at r = delta has no weight -> k = 1 .. m-1 on each side
    EXPECT_EQ(fiber_bonds_per_node(m, 0.0), 2.0 * (m - 1)) << m;
    EXPECT_EQ(fiber_bonds_per_node(m, 90.0), 2.0 * (m - 1)) << m;
    int k = 0;
    while ((k + 1) * std::sqrt(2.0) * kDx < m * kDx) k++;
    EXPECT_EQ(fiber_bonds_per_node(m, 45.0), 2.0 * k) << m;
    pdtest::report(format("lamina m=%g: fiber bonds per bulk node phi=0: %g, phi=45: %g", m,
                          fiber_bonds_per_node(m, 0.0), fiber_bonds_per_node(m, 45.0)));
  }
}

// the bulk factors the pair applied are those of the closed form (phi = 0) and the core's
// lattice sum
TEST(LaminaFiberBonds, BulkScalingFactorsAreTheLatticeValues)
{
  for (int m : {3, 4, 6}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, lamina_grid({m, 0.0, 0.5}));
    int dim = -1;
    auto pair = lmp->force->pair;
    const double *fiber = (const double *) pair->extract("lamina_scale_fiber", dim);
    const double *matrix = (const double *) pair->extract("lamina_scale_matrix", dim);
    ASSERT_NE(fiber, nullptr);
    ASSERT_NE(matrix, nullptr);
    const auto ref = pdfrac::square_grid_scales(*pdfrac::find_kernel("conical"),
                                                pdfrac::VolumeRule::HHB, m, 0.0, 0.5);
    EXPECT_NEAR(fiber[0], m * m / (m * m - 1.0), 1e-9) << m;
    EXPECT_NEAR(matrix[0], ref.matrix, 1e-9) << m;
    pdtest::report(
        format("lamina m=%g phi=0: bulk scaling matrix %.6f fiber %.6f", m, matrix[0], fiber[0]));
    pdtest::close_lammps(lmp);
  }
}

/* ----------------------------------------------------------------------
   breaking: under a uniform strain eps along the fibers (phi = 0), between the two
   critical stretches only matrix bonds break, exactly those stretched beyond s0_m; above
   s0_f the fiber bonds go too
------------------------------------------------------------------------- */

namespace {
// matrix bonds (stored once) per node of the periodic grid with stretch above s0 under
// x -> (1 + eps) x: the bond vectors (k, n) of the upper half plane with 0 < r < delta
int matrix_bonds_over(int m, double eps, double s0)
{
  int count = 0;
  for (int k = 0; k <= m; ++k)
    for (int n = -m; n <= m; ++n) {
      if (k == 0 && n <= 0) continue;
      const double r = std::sqrt((double) (k * k + n * n));
      if (!(r < m - 1e-9)) continue;
      const double s = std::sqrt((1 + eps) * (1 + eps) * k * k + n * n) / r - 1.0;
      if (pdfrac::CriticalStretch::breaks(s, s0)) count++;
    }
  return count;
}
}    // namespace

TEST(LaminaBreaking, FiberAndMatrixBondsBreakAtTheirOwnCriticalStretch)
{
  const int m = 3;
  const auto lc = constants(m * kDx);
  ASSERT_LT(2.0 * lc.s0_matrix, lc.s0_fiber);
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, lamina_grid({m, 0.0, 0.5}) +
               "compute dall all pd/damage/atom\n"
               "compute dm all pd/damage/atom bonds matrix\n"
               "compute df all pd/damage/atom bonds fiber\n"
               "compute dmmax all reduce max c_dm\ncompute dfmax all reduce max c_df\n"
               "compute dfmin all reduce min c_df\n"
               "thermo_style custom step pe f_PD_FAMILY[2] c_dmmax c_dfmax c_dfmin\nrun 0");
  const double nodes = evaluate(lmp, "count(all)");
  const double lx = evaluate(lmp, "lx");
  // a uniform stretch just below the fiber critical stretch
  const double eps1 = 0.999 * lc.s0_fiber;
  run(lmp, format("change_box all x final 0 %.17g remap units box\nrun 0", lx * (1 + eps1)));
  const double broken1 = evaluate(lmp, "f_PD_FAMILY[2]");
  EXPECT_EQ(broken1, nodes * matrix_bonds_over(m, eps1, lc.s0_matrix));
  EXPECT_GT(broken1, 0.0);
  EXPECT_EQ(evaluate(lmp, "c_dfmax"), 0.0);    // every fiber bond intact
  EXPECT_GT(evaluate(lmp, "c_dmmax"), 0.0);
  pdtest::report(format("lamina breaking: eps = 0.999 s0_f = %.5g: %g matrix bonds broken, fiber "
                        "damage %g",
                        eps1, broken1, evaluate(lmp, "c_dfmax")));
  // just above it: the fiber bonds along x (stretch eps) break, m - 1 stored per node
  const double eps2 = 1.001 * lc.s0_fiber;
  run(lmp, format("change_box all x final 0 %.17g remap units box\nrun 0", lx * (1 + eps2)));
  const double broken2 = evaluate(lmp, "f_PD_FAMILY[2]");
  EXPECT_EQ(broken2, nodes * (matrix_bonds_over(m, eps2, lc.s0_matrix) + (m - 1)));
  EXPECT_NEAR(evaluate(lmp, "c_dfmin"), 1.0, 1e-12);
  pdtest::close_lammps(lmp);
}

// the split damage adds up: all-bond damage is the volume-weighted mix of the two
TEST(LaminaBreaking, DamageSplitsIntoMatrixAndFiberParts)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 24 0 12 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 1800
pair_style pd/bond
pair_coeff 1 1 lamina 38.6e9 8.27e9 300 40e3 0.003 angle 0
fix pc all pd/precrack segment 0.0115 0.0 0.0115 0.006
compute dall all pd/damage/atom
compute dm all pd/damage/atom bonds matrix
compute df all pd/damage/atom bonds fiber
compute sall all reduce sum c_dall
compute sm all reduce sum c_dm
compute sf all reduce sum c_df
thermo_style custom step c_sall c_sm c_sf
run 0
)");
  const auto all = pdtest::per_atom_compute(lmp, "dall");
  const auto dm = pdtest::per_atom_compute(lmp, "dm");
  const auto df = pdtest::per_atom_compute(lmp, "df");
  pdtest::close_lammps(lmp);
  int both = 0;
  for (const auto &kv : all) {
    const double a = kv.second, m = dm.at(kv.first), f = df.at(kv.first);
    // a mix of the two lies between them
    EXPECT_LE(a, std::max(m, f) + 1e-12);
    EXPECT_GE(a, std::min(m, f) - 1e-12);
    if (m > 0.0 && f > 0.0) both++;
  }
  EXPECT_GT(both, 0);    // the pre-crack across the fibers cuts fiber and matrix bonds
}

/* ----------------------------------------------------------------------
   fix pd/fiber: a region of another fiber angle, per-bond storage, restart
------------------------------------------------------------------------- */

TEST(LaminaRegions, FixPdFiberSetsTheAngleOfItsGroup)
{
  // left half phi = 0 (pair_coeff), right half phi = 90 (fix): under a strain along x the
  // bulk nodes of each half have the energy of their own angle's periodic grid
  const int m = 3, n = 40;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, format(R"(
units si
dimension 2
boundary p p p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region box prism 0 %g 0 %g -0.5 0.5 0 0 0
create_box 1 box
create_atoms 1 box
set group all volume 1.0e-6
set group all density 1800
region right block %g INF INF INF INF INF units lattice
group right region right
fix f90 right pd/fiber angle 90
pair_style pd/bond
)",
                  n, 11, n / 2) +
               format("pair_coeff 1 1 lamina %.17g %.17g %.17g %.17g %.17g angle 0\n", kE11, kE22,
                      kGm, kGf, m * kDx) +
               "compute w all pd/energy/atom\nrun 0\n");
  const double lx = evaluate(lmp, "lx");
  run(lmp, format("change_box all x final 0 %.17g remap units box\nrun 0", lx * (1 + kStrain)));
  const auto w = pdtest::per_atom_compute(lmp, "w");
  const auto x = pdtest::reference_positions(lmp);
  pdtest::close_lammps(lmp);
  // the periodic single-angle references
  auto reference = [&](double phi) {
    LAMMPS *l = pdtest::open_lammps();
    run(l, lamina_grid({m, phi, 0.5}));
    const double v = energy_density(l, 0.0, kStrain, 0, 0);
    pdtest::close_lammps(l);
    return v;
  };
  const double w0 = reference(0.0), w90 = reference(90.0);
  EXPECT_GT(w0, 2.0 * w90);
  int checked = 0;
  for (const auto &kv : w) {
    const double xn = x.at(kv.first)[0] / kDx;
    // nodes more than a horizon from both region borders (x = 0 and x = n/2)
    if (std::fabs(xn - n / 4.0) < n / 4.0 - m - 1) {
      EXPECT_NEAR(kv.second, w0, 1e-9 * w0);
      checked++;
    }
    if (std::fabs(xn - 3 * n / 4.0) < n / 4.0 - m - 1) {
      EXPECT_NEAR(kv.second, w90, 1e-9 * w0);
      checked++;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(LaminaStorage, PerBondStorageGivesTheTableEnergies)
{
  for (double phi : {0.0, 25.0}) {
    double w[2];
    for (int k = 0; k < 2; ++k) {
      LAMMPS *lmp = pdtest::open_lammps();
      run(lmp, lamina_grid({4, phi, 0.25, k ? "storage bond" : "storage table"}));
      w[k] = energy_density(lmp, phi, kStrain, 0.3 * kStrain, 0.5 * kStrain);
      pdtest::close_lammps(lmp);
    }
    EXPECT_NEAR(w[1], w[0], 1e-12 * w[0]) << phi;
  }
}

// nodes off the grid: (nearly) every bond its own length, more than the table holds (60
// cells: found when the table is made; 100: while the build scans the bonds). The per-bond
// storage the build falls back to keeps which bonds are fibers (no-fail ones at an edge): a
// stretch between the matrix's and the fibers' critical stretch breaks the same bonds as
// storage bond (which never indexes the geometry) and leaves the same energy
TEST(LaminaStorage, FallingBackToPerBondStorageKeepsTheFiberBonds)
{
  for (int cells : {60, 100}) {
    double pe[2], broken[2], fiber_damage[2];
    for (int k = 0; k < 2; ++k) {
      LAMMPS *lmp = pdtest::open_lammps();
      run(lmp, format(R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 %.0f 0 %.0f -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 1800
displace_atoms all random 0.00005 0.00005 0 4711 units box
region edge block INF 10 INF INF INF INF units lattice
group edge region edge
pair_style pd/bond )",
                      cells, cells) +
                   (k ? "storage bond" : "") + R"(
pair_coeff 1 1 lamina 38.6e9 8.27e9 300 40e3 0.003 angle 30
fix keep edge pd/nofail
compute df all pd/damage/atom bonds fiber
compute sf all reduce sum c_df
thermo_style custom step pe f_PD_FAMILY[2] c_sf
run 0
variable ux atom 0.01*x
displace_atoms all move v_ux 0 0 units box
run 0
)");
      auto fam = dynamic_cast<LAMMPS_NS::FixPDFamily *>(
          pdfrac::compat::fix_by_id(lmp->modify, "PD_FAMILY"));
      ASSERT_TRUE(fam);
      EXPECT_FALSE(fam->table_storage());
      pe[k] = evaluate(lmp, "pe");
      broken[k] = evaluate(lmp, "f_PD_FAMILY[2]");
      fiber_damage[k] = evaluate(lmp, "c_sf");
      pdtest::close_lammps(lmp);
    }
    pdtest::report(format("lamina on %.0f^2 nodes off the grid, per-bond storage found by the "
                          "build vs asked for: %.0f and %.0f bonds broken at 1 %% stretch",
                          cells, broken[0], broken[1]));
    EXPECT_GT(broken[1], 0.0);
    EXPECT_EQ(broken[0], broken[1]) << cells;
    EXPECT_EQ(fiber_damage[0], fiber_damage[1]) << cells;
    EXPECT_EQ(fiber_damage[1], 0.0);    // the fibers stay intact
    EXPECT_NEAR(pe[0], pe[1], 1e-12 * pe[1]) << cells;
  }
}

TEST(LaminaRestart, RoundTripKeepsFiberBondsAndTheirBreaking)
{
  // the seed's scaling along the grid, and scaling moments (the default) off it
  for (const Grid &g : {Grid{3, 0.0, 0.5}, Grid{4, 25.0, 0.0}}) {
    const std::string file = "test_lamina.restart";
    const int m = g.m;
    const auto lc = constants(m * kDx);
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, lamina_grid(g) +
                 "compute df all pd/damage/atom bonds fiber\n"
                 "compute dfmax all reduce max c_df\n"
                 "thermo_style custom step pe f_PD_FAMILY[2] c_dfmax\n"
                 "run 0\nwrite_restart " +
                 file);
    const double lx = evaluate(lmp, "lx");
    const std::string stretch = format("change_box all x final 0 %.17g remap units box\nrun 0",
                                       lx * (1 + 0.5 * lc.s0_fiber));
    run(lmp, stretch);
    const double pe = evaluate(lmp, "pe"), broken = evaluate(lmp, "f_PD_FAMILY[2]");
    pdtest::close_lammps(lmp);

    lmp = pdtest::open_lammps();
    run(lmp, "read_restart " + file +
                 "\ncompute df all pd/damage/atom bonds fiber\ncompute dfmax all reduce max c_df\n"
                 "run 0\nthermo_style custom step pe f_PD_FAMILY[2] c_dfmax\nrun 0");
    run(lmp, stretch);
    EXPECT_NEAR(evaluate(lmp, "pe"), pe, 1e-12 * pe) << g.phi;
    EXPECT_EQ(evaluate(lmp, "f_PD_FAMILY[2]"), broken) << g.phi;
    EXPECT_GT(broken, 0.0) << g.phi;
    EXPECT_EQ(evaluate(lmp, "c_dfmax"), 0.0);
    pdtest::close_lammps(lmp);
    std::remove(file.c_str());
  }
}

/* ---------------------------------------------------------------------- */

TEST(LaminaInput, ErrorsNameTheProblem)
{
  const std::string grid = R"(
units si
dimension 2
boundary p p p
atom_style peri
atom_modify map array
lattice sq 0.001
region box block 0 12 0 12 -0.5 0.5
create_box 2 box
create_atoms 1 box
set group all volume 1.0e-6
set group all density 1800
pair_style pd/bond
)";
  auto error = [&](const std::string &coeff) {
    LAMMPS *lmp = pdtest::open_lammps();
    const std::string e = pdtest::error_of(lmp, grid + coeff);
    pdtest::close_lammps(lmp);
    return e;
  };
  EXPECT_NE(error("pair_coeff 1 1 lamina 8e9 38e9 300 4e4 0.003").find("E11 must be >= E22"),
            std::string::npos);
  EXPECT_NE(error("pair_coeff 1 1 lamina 38e9 8e9 300 100 0.003").find("Gf must exceed Gm"),
            std::string::npos);
  EXPECT_NE(error("pair_coeff 1 2 lamina 38e9 8e9 300 4e4 0.003").find("property of one type"),
            std::string::npos);
  EXPECT_NE(error("pair_coeff 1 1 lamina 38e9 8e9 300 4e4 0.003 band 2").find("band must be"),
            std::string::npos);
  EXPECT_NE(error("pair_coeff 1 1 lamina 38e9 8e9 300 4e4 0.003 color red").find("unknown keyword"),
            std::string::npos);
  {
    LAMMPS *lmp = pdtest::open_lammps();
    std::string c = grid + "pair_coeff * * lamina 38e9 8e9 300 4e4 0.003\nrun 0";
    c.replace(c.find("pair_style pd/bond"), 18, "pair_style pd/bond compat pmb");
    EXPECT_NE(pdtest::error_of(lmp, c).find("cannot be used with compat pmb"), std::string::npos);
    pdtest::close_lammps(lmp);
  }
  // styles that would act on nothing, and fiber bonds left without their lamina
  {
    LAMMPS *lmp = pdtest::open_lammps();
    const std::string iso = grid + "pair_coeff * * 72e9 3.8 0.003\n";
    EXPECT_NE(pdtest::error_of(lmp, iso + "fix f all pd/fiber angle 30\nrun 0")
                  .find("has no node of a lamina type"),
              std::string::npos);
    pdtest::close_lammps(lmp);
    lmp = pdtest::open_lammps();
    EXPECT_NE(pdtest::error_of(lmp, iso + "compute d all pd/damage/atom bonds fiber\n"
                                          "compute m all reduce max c_d\n"
                                          "thermo_style custom step c_m\nrun 0")
                  .find("hold no fiber bonds"),
              std::string::npos);
    pdtest::close_lammps(lmp);
    lmp = pdtest::open_lammps();
    EXPECT_NE(pdtest::error_of(lmp, grid + "pair_coeff * * lamina 38e9 8e9 300 4e4 0.003\nrun 0\n"
                                           "pair_coeff 1 1 72e9 3.8 0.003\nrun 0")
                  .find("no longer a lamina type"),
              std::string::npos);
    pdtest::close_lammps(lmp);
  }
  LAMMPS *lmp = pdtest::open_lammps();
  EXPECT_NE(pdtest::error_of(lmp, "units si\nboundary p p p\natom_style peri\natom_modify map "
                                  "array\nlattice sc 0.001\nregion box block 0 12 0 12 0 12\n"
                                  "create_box 1 box\ncreate_atoms 1 box\nset group all volume "
                                  "1e-9\nset group all density 1800\npair_style pd/bond\n"
                                  "pair_coeff 1 1 lamina 38e9 8e9 300 4e4 0.003\nrun 0")
                .find("plane-stress"),
            std::string::npos);
  pdtest::close_lammps(lmp);
}

TEST(LaminaInput, AskedNu12AndG12AreWarnedAboutAndNotUsed)
{
  const std::string log = "test_lamina_warn.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  std::string c = lamina_grid({3, 0.0, 0.5});
  const std::string at = " angle ";
  c.insert(c.find(at), " nu12 0.26 G12 4.14e9");
  run(lmp, c);
  const double w_asked = energy_density(lmp, 0.0, kStrain, 0.0, kStrain);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  run(lmp, lamina_grid({3, 0.0, 0.5}));
  const double w_plain = energy_density(lmp, 0.0, kStrain, 0.0, kStrain);
  pdtest::close_lammps(lmp);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(log.c_str());
  EXPECT_NE(text.find("WARNING: Pair coeff pd/bond lamina: nu12 = 0.26 cannot be modelled"),
            std::string::npos);
  EXPECT_NE(text.find("WARNING: Pair coeff pd/bond lamina: G12 = 4.14e+09 cannot be modelled"),
            std::string::npos);
  // the model's own nu12 and G12 are used
  EXPECT_EQ(w_asked, w_plain);
}

// near a free edge across the fibers the fiber lines are cut: with the surface correction
// each node's bonds are scaled by its own sums, and the edge nodes' energy under a strain
// along the fibers comes much closer to the bulk value
TEST(LaminaSurface, EdgeNodesAreStiffenedWithTheSurfaceCorrection)
{
  auto edge_over_bulk = [](const std::string &style) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, std::string(R"(
units si
dimension 2
boundary s p p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region box block 0 30 0 11 -0.5 0.5
create_box 1 box
create_atoms 1 box
set group all volume 1.0e-6
set group all density 1800
pair_style pd/bond )") +
                 style + R"(
pair_coeff 1 1 lamina 38.6e9 8.27e9 200 40e3 0.003 angle 0
compute w all pd/energy/atom
run 0
variable ux atom 1.0e-5*x
displace_atoms all move v_ux 0 0 units box
run 0
)");
    const auto w = pdtest::per_atom_compute(lmp, "w");
    const auto x = pdtest::reference_positions(lmp);
    pdtest::close_lammps(lmp);
    double edge = 0.0, bulk = 0.0;
    for (const auto &kv : w) {
      const double xn = x.at(kv.first)[0] / 1.0e-3;
      if (std::fabs(xn - 0.5) < 0.1) edge = kv.second;     // first column
      if (std::fabs(xn - 15.5) < 0.1) bulk = kv.second;    // middle column
    }
    return edge / bulk;
  };
  const double plain = edge_over_bulk(""), corrected = edge_over_bulk("surface energy");
  pdtest::report(format("lamina edge node W / bulk W: %.4f without, %.4f with surface energy",
                        plain, corrected));
  EXPECT_LT(plain, 0.75);    // about half of each family is missing
  EXPECT_LT(std::fabs(corrected - 1.0), 0.5 * std::fabs(plain - 1.0));
}
