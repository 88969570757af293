/* the damage laws of pair_style pd/bond through LAMMPS: the Weibull critical stretch
   (damage weibull k <k> scale <lambda> seed <seed>) breaks each bond at s0 lambda
   (-ln U)^(1/k), U drawn from the bond's node IDs; its bonds break where the formula says,
   in the proportions of the Weibull distribution, the same after a restart; and the laws'
   keyword forms */

#include "lmp_fixture.h"

#include "core/damage_law.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <map>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdfrac::WeibullCriticalStretch;
using pdtest::format;
using pdtest::run;

namespace {
// two nodes 1 apart (IDs 1 and 2), delta 1.5, full volumes: one bond, s0 = 0.01; a
// displacement u of node 2 is a stretch u
const char *kTwoNodes = R"(
units si
dimension 2
boundary f f p
atom_style peri
atom_modify map array
region box block -3 3 -3 3 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 1.0 0.0 0.0 units box
set group all volume 0.1
set group all density 1000
group b id 2
)";
const char *kTwoNodesTail = R"(
pair_coeff * * raw 1.0e4 1.5 0.01
compute bonds all pd/bonds
thermo_style custom step pe c_bonds[2]
run 0
)";

// is the bond broken after node 2 is moved to a stretch s (one run 0)
bool broken_at(const std::string &style, double s)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, std::string(kTwoNodes) + style + "\n" + kTwoNodesTail);
  run(lmp, format("displace_atoms b move %.17g 0 0 units box\nrun 0", s));
  const bool broken = pdtest::compute_vector(lmp, "bonds", 2) == 1.0;
  pdtest::close_lammps(lmp);
  return broken;
}
}    // namespace

TEST(WeibullLaw, TheBondBreaksAtItsDrawnCriticalStretch)
{
  const double s0 = 0.01;
  for (const int seed : {1, 2, 77, 2147483647}) {
    const double k = 4.0, scale = 1.25;
    const double t = s0 * WeibullCriticalStretch::factor(k, scale, seed, 1, 2, 0);
    const std::string style =
        format("pair_style pd/bond volume full damage weibull k 4 scale 1.25 seed %.0f", seed);
    EXPECT_FALSE(broken_at(style, 0.999 * t)) << "seed " << seed << ", s0 of the bond " << t;
    EXPECT_TRUE(broken_at(style, 1.001 * t)) << "seed " << seed << ", s0 of the bond " << t;
  }
  // the plain law at the same stretch, for contrast: the Weibull draw moved the threshold
  EXPECT_TRUE(broken_at("pair_style pd/bond volume full", 1.001 * s0));
}

namespace {
// a 2D plate of 30 x 30 nodes 1 mm apart, delta 3.2 mm (bonds up to sqrt(10) spacings),
// full volumes: every bond has the stretch e after the expansion x -> (1 + e) x
const char *kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0.0
region plate block 0 30 0 30 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 2440.0
)";
const double kS0 = 1.0e-3, kDelta = 3.2e-3;

std::string weibull_plate(double k, double scale, int seed)
{
  return std::string(kPlate) +
         format("pair_style pd/bond volume full damage weibull k %.17g scale %.17g seed %.0f\n", k,
                scale, seed) +
         format("pair_coeff * * raw 1.0e20 %.17g %.17g\n", kDelta, kS0) +
         "compute bonds all pd/bonds\nthermo_style custom step pe c_bonds[1] c_bonds[2]\nrun 0\n";
}

struct Pair {
  std::uint64_t i, j;
};

// the node pairs within the horizon, by node ID
std::vector<Pair> bonds_of(LAMMPS *lmp)
{
  const auto x0 = pdtest::reference_positions(lmp);
  std::vector<Pair> out;
  for (auto a = x0.begin(); a != x0.end(); ++a)
    for (auto b = std::next(a); b != x0.end(); ++b) {
      const double dx = b->second[0] - a->second[0], dy = b->second[1] - a->second[1];
      if (dx * dx + dy * dy <= kDelta * kDelta)
        out.push_back({(std::uint64_t) a->first, (std::uint64_t) b->first});
    }
  return out;
}
}    // namespace

// the plate stretched in steps: each step breaks exactly the bonds whose drawn s0 is below
// the stretch, and the broken share follows the Weibull CDF 1 - exp(-(e / (s0 lambda))^k)
TEST(WeibullLaw, BrokenShareFollowsTheWeibullDistribution)
{
  const double k = 5.0, scale = 1.1;
  const int seed = 20261224;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, weibull_plate(k, scale, seed));
  const auto bonds = bonds_of(lmp);
  const double nbond = pdtest::compute_vector(lmp, "bonds", 1);
  ASSERT_EQ(nbond, (double) bonds.size()) << "the test's bond list must be pd/bond's";
  ASSERT_GT(nbond, 10000.0);
  double done = 0.0;
  for (const double p : {0.05, 0.3, 0.5, 0.7, 0.95}) {
    const double e = kS0 * scale * std::pow(-std::log(1.0 - p), 1.0 / k);
    // x -> (1 + e) x from the reference: the node at x moves by (e - done) x / (1 + done)
    run(lmp, format("variable ux atom %.17g*x\nvariable uy atom %.17g*y\n", (e - done) / (1 + done),
                    (e - done) / (1 + done)) +
                 "displace_atoms all move v_ux v_uy 0 units box\nrun 0");
    done = e;
    int expected = 0, near = 0;
    for (const auto &b : bonds) {
      const double t = kS0 * WeibullCriticalStretch::factor(k, scale, seed, b.i, b.j, 0);
      if (t < e) expected++;
      if (std::fabs(t - e) < 1e-9 * e) near++;    // within round-off of the stretch
    }
    const double broken = pdtest::compute_vector(lmp, "bonds", 2);
    EXPECT_NEAR(broken, expected, near) << "stretch " << e;
    EXPECT_NEAR(broken / nbond, p, 4.5 * std::sqrt(p * (1.0 - p) / nbond)) << "stretch " << e;
    pdtest::report(format("Weibull k 5 scale 1.1: stretch %.4g breaks %.0f of %.0f bonds "
                          "(share %.4f, CDF %.4f)",
                          e, broken, nbond, broken / nbond, p));
  }
  pdtest::close_lammps(lmp);
}

// another seed breaks other bonds, about as many
TEST(WeibullLaw, TheSeedChoosesTheBonds)
{
  const double k = 5.0, scale = 1.0;
  const double e = kS0 * scale * std::pow(std::log(2.0), 1.0 / k);    // the median
  std::vector<std::map<long, double>> damage;
  for (const int seed : {3, 4}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, weibull_plate(k, scale, seed) + "compute dmg all pd/damage/atom\n" +
                 format("variable ux atom %.17g*x\nvariable uy atom %.17g*y\n", e, e) +
                 "displace_atoms all move v_ux v_uy 0 units box\nrun 0");
    damage.push_back(pdtest::per_atom_compute(lmp, "dmg"));
    pdtest::close_lammps(lmp);
  }
  int differ = 0;
  for (const auto &kv : damage[0])
    if (kv.second != damage[1].at(kv.first)) differ++;
  EXPECT_GT(differ, 800) << "of 900 nodes";
}

// the draw does not depend on how the bond geometries are stored (a table entry or per bond)
TEST(WeibullLaw, TableAndPerBondStorageBreakTheSameBonds)
{
  const double e = kS0 * 1.1 * std::pow(std::log(2.0), 1.0 / 5.0);
  std::vector<std::map<long, double>> damage;
  for (const char *storage : {"table", "bond"}) {
    std::string deck = weibull_plate(5.0, 1.1, 8);
    deck.replace(deck.find("volume full"), 11, std::string("volume full storage ") + storage);
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, deck + "compute dmg all pd/damage/atom\n" +
                 format("variable ux atom %.17g*x\nvariable uy atom %.17g*y\n", e, e) +
                 "displace_atoms all move v_ux v_uy 0 units box\nrun 0");
    EXPECT_GT(pdtest::compute_vector(lmp, "bonds", 2), 1000.0) << storage;
    damage.push_back(pdtest::per_atom_compute(lmp, "dmg"));
    pdtest::close_lammps(lmp);
  }
  EXPECT_EQ(damage[0], damage[1]);
}

/* ----------------------------------------------------------------------
   restart: the law and its values come back, and with the node IDs the same draws
------------------------------------------------------------------------- */

namespace {
const char *kCrackedPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 60 0 30 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 2440
pair_style pd/bond damage weibull k 3 scale 1.0 seed 1951
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.0075 0.015 0.0075
region top block INF INF 29 30 INF INF
region bottom block INF INF 0 1 INF INF
group top region top
group bottom region bottom
region edges block INF INF 3 27 INF INF side out
group edges region edges
timestep 5.0e-8
)";
const char *kLoads = R"(
fix keep edges pd/nofail
fix pull_top top addforce 0.0 3.0e10 0.0
fix pull_bottom bottom addforce 0.0 -3.0e10 0.0
fix nve all nve
compute bonds all pd/bonds
compute dmg all pd/damage/atom
thermo_style custom step pe ke c_bonds[2]
)";
}    // namespace

TEST(WeibullLaw, RestartGivesTheSameBreaking)
{
  const std::string file = "pdfrac_test_weibull_restart.bin";
  LAMMPS *straight = pdtest::open_lammps();
  run(straight, std::string(kCrackedPlate) + kLoads + "run 200\n");
  const double broken200 = pdtest::compute_vector(straight, "bonds", 2);

  LAMMPS *first = pdtest::open_lammps();
  run(first, std::string(kCrackedPlate) + kLoads + "run 100\nwrite_restart " + file + "\n");
  const double broken100 = pdtest::compute_vector(first, "bonds", 2);
  pdtest::close_lammps(first);

  LAMMPS *second = pdtest::open_lammps();
  run(second, "read_restart " + file + "\ntimestep 5.0e-8\n" + kLoads + "run 100\n");
  EXPECT_GT(broken200, broken100 + 100) << "the crack must grow for the test to mean something";
  EXPECT_EQ(pdtest::compute_vector(second, "bonds", 2), broken200);
  const auto da = pdtest::per_atom_compute(straight, "dmg"),
             db = pdtest::per_atom_compute(second, "dmg");
  int differ = 0;
  for (const auto &kv : da)
    if (kv.second != db.at(kv.first)) differ++;
  EXPECT_EQ(differ, 0);

  // the same plate with the plain law breaks other bonds: the restart kept the law
  LAMMPS *plain = pdtest::open_lammps();
  std::string deck = kCrackedPlate;
  deck.replace(deck.find(" damage weibull k 3 scale 1.0 seed 1951"),
               std::string(" damage weibull k 3 scale 1.0 seed 1951").size(), "");
  run(plain, deck + kLoads + "run 200\n");
  EXPECT_NE(pdtest::compute_vector(plain, "bonds", 2), broken200);
  pdtest::close_lammps(plain);
  pdtest::close_lammps(straight);
  pdtest::close_lammps(second);
  std::remove(file.c_str());
}

/* ----------------------------------------------------------------------
   the keyword forms
------------------------------------------------------------------------- */

// damage beta phi_c is the law raised; beta = 0 and 'damage critical' are Silling's law
TEST(DamageKeyword, UnnamedValuesAreTheLawRaised)
{
  const double s0 = 0.01;
  // with one bond neither node is damaged before it breaks: every form breaks above s0
  for (const char *style : {"pair_style pd/bond volume full damage 2.0 0.2",
                            "pair_style pd/bond volume full damage raised 2.0 0.2",
                            "pair_style pd/bond volume full damage critical",
                            "pair_style pd/bond volume full damage 0.0 0.5"}) {
    EXPECT_FALSE(broken_at(style, 0.999 * s0)) << style;
    EXPECT_TRUE(broken_at(style, 1.001 * s0)) << style;
  }
  // a later pair_style command starts from the default law again
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, std::string(kTwoNodes) +
               "pair_style pd/bond volume full damage weibull k 4 scale 3.0 seed 9\n"
               "pair_style pd/bond volume full\n" +
               kTwoNodesTail +
               format("displace_atoms b move %.17g 0 0 units box\nrun 0", 1.001 * s0));
  EXPECT_EQ(pdtest::compute_vector(lmp, "bonds", 2), 1.0);
  pdtest::close_lammps(lmp);
}
