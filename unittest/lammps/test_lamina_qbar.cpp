/* pair pd/bond lamina types, scaling moments: the effective stiffness of periodic node sets
   under homogeneous strains is the classical rotated orthotropic Qbar (Q11, Q22, Q12, Q66,
   Q16, Q26) of the model's constants, for fiber angles 0-90 degrees, on axis-aligned square
   grids, grids rotated by atan(3/4) and atan(1/2), and a grid whose nodes are moved by up to
   0.2 spacings, at m = 4, 6 (and 8 at two angles). The reference is the textbook
   transformation (Jones, Mechanics of Composite Materials, eq. 2.85) written here; the
   measured Qbar comes from the energy of six strain states, each at +/- strain. The seed's
   scaling misses the same reference off the lattice lines (a case that shows the test can
   fail, and the log's warning that names the worst component). */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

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

enum class GridKind { Aligned, Rotated34, Rotated12, Perturbed };

struct QbarCase {
  GridKind grid;
  int m;
  double phi;
};

const char *grid_name(GridKind g)
{
  switch (g) {
  case GridKind::Aligned:
    return "aligned";
  case GridKind::Rotated34:
    return "rotated34";
  case GridKind::Rotated12:
    return "rotated12";
  default:
    return "perturbed";
  }
}

// the smallest commensurate periodic box longer than 2 m + 5 spacings, its node count, and
// the lattice command
struct NodeSet {
  double edge;    // in spacings
  long nodes;
  std::string lattice;
};

NodeSet node_set(GridKind g, int m)
{
  const double min_edge = 2 * m + 5;
  NodeSet s;
  if (g == GridKind::Aligned || g == GridKind::Perturbed) {
    s.edge = std::ceil(min_edge);
    s.nodes = (long) (s.edge * s.edge);
    s.lattice = format("lattice sq %.17g origin 0.5 0.5 0", kDx);
    return s;
  }
  // lattice vectors (b, a)/c and (-a, b)/c: the grid rotated by atan(a/b); c k spacings
  // along x and y are lattice translations
  const int a = g == GridKind::Rotated34 ? 3 : 1, b = g == GridKind::Rotated34 ? 4 : 2;
  const double c = std::sqrt((double) (a * a + b * b));
  const int k = (int) std::ceil(min_edge / c - 1e-9);
  s.edge = c * k;
  s.nodes = (long) (a * a + b * b) * k * k;
  s.lattice = format("lattice custom %.17g a1 %.17g %.17g 0 a2 %.17g %.17g 0 a3 0 0 1 ", kDx, b / c,
                     a / c, -a / c, b / c) +
      "basis 0 0 0 origin 0.3183098861837907 0.2718281828459045 0";
  return s;
}

std::string lamina_input(const QbarCase &k, const std::string &scaling)
{
  const NodeSet s = node_set(k.grid, k.m);
  const double L = s.edge * kDx;
  std::string c = "units si\ndimension 2\nboundary p p p\natom_style peri\natom_modify map array\n";
  c += s.lattice + "\n";
  c += format("region box prism 0 %.17g 0 %.17g %.17g %.17g 0 0 0 units box\n", L, L, -0.5 * kDx,
              0.5 * kDx);
  c += "create_box 1 box\ncreate_atoms 1 box\n";
  if (k.grid == GridKind::Perturbed)
    c += format("displace_atoms all random %.17g %.17g 0 20121 units box\n",
                0.2 * kDx / std::sqrt(2.0), 0.2 * kDx / std::sqrt(2.0));
  c += format("set group all volume %.17g\nset group all density 1800\n", kDx * kDx);
  c += "pair_style pd/bond\n";
  c += format("pair_coeff 1 1 lamina %.17g %.17g %.17g %.17g %.17g", kE11, kE22, kGm, kGf,
              k.m * kDx);
  c += format(" angle %.17g ", k.phi) + scaling + "\n";
  c += "thermo_style custom step pe\nrun 0\n";
  return c;
}

// energy density per node (pe / nodes, equal volumes) of the box deformation
// x' = (1 + exx) x + gxy y, y' = (1 + eyy) y, averaged over +/- strain
double energy(LAMMPS *lmp, double exx, double eyy, double gxy)
{
  const double lx = evaluate(lmp, "lx"), ly = evaluate(lmp, "ly");
  double w = 0.0;
  for (double sign : {1.0, -1.0}) {
    run(lmp, format("change_box all x final 0 %.17g y final 0 %.17g xy final %.17g remap units "
                    "box\nrun 0",
                    lx * (1.0 + sign * exx), ly * (1.0 + sign * eyy), sign * gxy * ly));
    w += 0.5 * evaluate(lmp, "pe") / evaluate(lmp, "count(all)");
    run(lmp,
        format("change_box all x final 0 %.17g y final 0 %.17g xy final 0 remap units box", lx, ly));
  }
  return w;
}

// Q11, Q22, Q12, Q66, Q16, Q26 from W = 1/2 e^T Q e (engineering shear)
std::vector<double> measure(LAMMPS *lmp)
{
  const double e = kStrain, e2 = e * e;
  const double wx = energy(lmp, e, 0, 0), wy = energy(lmp, 0, e, 0), wg = energy(lmp, 0, 0, e);
  const double wxy = energy(lmp, e, e, 0), wxg = energy(lmp, e, 0, e), wyg = energy(lmp, 0, e, e);
  return {2 * wx / e2, 2 * wy / e2, (wxy - wx - wy) / e2, 2 * wg / e2, (wxg - wx - wg) / e2,
          (wyg - wy - wg) / e2};
}

// the classical rotated Qbar of the model's forced constants (nu12 = 1/3, G12 = Q22/3)
std::vector<double> classical(double phi_deg)
{
  const double denom = 1.0 - kE22 / (9.0 * kE11);
  const double q11 = kE11 / denom, q22 = kE22 / denom, q12 = q22 / 3.0, q66 = q22 / 3.0;
  const double c = std::cos(phi_deg * kPi / 180.0), s = std::sin(phi_deg * kPi / 180.0);
  const double c2 = c * c, s2 = s * s;
  return {q11 * c2 * c2 + 2 * (q12 + 2 * q66) * c2 * s2 + q22 * s2 * s2,
          q11 * s2 * s2 + 2 * (q12 + 2 * q66) * c2 * s2 + q22 * c2 * c2,
          (q11 + q22 - 4 * q66) * c2 * s2 + q12 * (c2 * c2 + s2 * s2),
          (q11 + q22 - 2 * q12 - 2 * q66) * c2 * s2 + q66 * (c2 * c2 + s2 * s2),
          (q11 - q12 - 2 * q66) * c2 * c * s + (q12 - q22 + 2 * q66) * c * s * s2,
          (q11 - q12 - 2 * q66) * c * s * s2 + (q12 - q22 + 2 * q66) * c2 * c * s};
}

const char *kComponent[6] = {"Q11", "Q22", "Q12", "Q66", "Q16", "Q26"};

// the largest error in units of Q11, and which component
double worst_error(const std::vector<double> &got, const std::vector<double> &want, int &which)
{
  const double q11 = kE11 / (1.0 - kE22 / (9.0 * kE11));
  double worst = 0.0;
  which = 0;
  for (int k = 0; k < 6; k++)
    if (std::fabs(got[k] - want[k]) > std::fabs(worst)) {
      worst = got[k] - want[k];
      which = k;
    }
  return worst / q11;
}

std::vector<QbarCase> qbar_cases()
{
  std::vector<QbarCase> out;
  for (GridKind g :
       {GridKind::Aligned, GridKind::Rotated34, GridKind::Rotated12, GridKind::Perturbed}) {
    for (int m : {4, 6})
      for (int phi = 0; phi <= 90; phi += 10) out.push_back({g, m, (double) phi});
    for (double phi : {25.0, 65.0}) out.push_back({g, 8, phi});
  }
  return out;
}

std::string case_name(const ::testing::TestParamInfo<QbarCase> &info)
{
  return std::string(grid_name(info.param.grid)) + "_m" + std::to_string(info.param.m) + "_phi" +
      std::to_string((int) info.param.phi);
}

class LaminaQbar : public ::testing::TestWithParam<QbarCase> {};

}    // namespace

TEST_P(LaminaQbar, AllSixComponentsAreTheRotatedClassicalQbar)
{
  const QbarCase k = GetParam();
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, lamina_input(k, ""));
  ASSERT_EQ((long) evaluate(lmp, "count(all)"), node_set(k.grid, k.m).nodes);
  const auto got = measure(lmp);
  pdtest::close_lammps(lmp);
  const auto want = classical(k.phi);
  int which = 0;
  const double worst = worst_error(got, want, which);
  pdtest::report(std::string("lamina Qbar ") + grid_name(k.grid) +
                 format(" m=%g phi=%g: worst %+.2e Q11 (", k.m, k.phi, worst) +
                 kComponent[which] + ")");
  // the fit makes the bulk families' moments Qbar to round-off; the bound is 2 %
  for (int c = 0; c < 6; c++)
    EXPECT_NEAR(got[c], want[c], 1.0e-6 * want[0] + 1.0e-6 * std::fabs(want[1]))
        << kComponent[c] << " " << grid_name(k.grid) << " m=" << k.m << " phi=" << k.phi;
}

INSTANTIATE_TEST_SUITE_P(Grids, LaminaQbar, ::testing::ValuesIn(qbar_cases()), case_name);

TEST(LaminaQbarSeed, SeedScalingMissesQbarOffTheLatticeLinesAndTheLogSaysSo)
{
  // the seed's fiber line at 30 degrees on the atan(3/4) grid: the nearest lattice line is
  // 6.9 degrees off the fibers
  const QbarCase k{GridKind::Rotated34, 4, 30.0};
  const std::string log = "test_lamina_qbar_seed.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  run(lmp, lamina_input(k, "scaling seed band 0.25"));
  const auto got = measure(lmp);
  pdtest::close_lammps(lmp);
  int which = 0;
  const double worst = worst_error(got, classical(k.phi), which);
  EXPECT_GT(std::fabs(worst), 0.05) << kComponent[which];
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(log.c_str());
  EXPECT_NE(text.find("the bulk families' stiffness deviates from Qbar"), std::string::npos);
  EXPECT_NE(text.find("scaling seed"), std::string::npos);
}

TEST(LaminaQbarSymmetry, RightAnglesGiveTheSameBondsAndNearbyAnglesTheSameStiffness)
{
  // fibers along a grid line in four directions are one lamina: the same bonds and the same
  // energy under a strain along the fibers; a hundred-thousandth of a degree off the line
  // changes the energy at that order only (bonds of vanishing weight may join)
  auto energy_along = [](double phi, double &bonds) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, lamina_input({GridKind::Aligned, 4, phi}, "") +
                 "thermo_style custom step pe f_PD_FAMILY[1]\nrun 0");
    bonds = evaluate(lmp, "f_PD_FAMILY[1]");
    const double c = std::cos(phi * kPi / 180.0), s = std::sin(phi * kPi / 180.0);
    const double e = kStrain;
    // the strain e along (c, s): exx = e c^2, eyy = e s^2, gxy = 2 e c s
    const double w = energy(lmp, e * c * c, e * s * s, 2.0 * e * c * s);
    pdtest::close_lammps(lmp);
    return w;
  };
  double b0 = 0.0, b = 0.0;
  const double w0 = energy_along(0.0, b0);
  for (double phi : {90.0, 180.0, 270.0, -90.0}) {
    const double w = energy_along(phi, b);
    EXPECT_EQ(b, b0) << phi;
    EXPECT_NEAR(w, w0, 1e-9 * w0) << phi;
  }
  const double w = energy_along(89.99999, b);
  EXPECT_NEAR(w, w0, 1e-5 * w0);
}
