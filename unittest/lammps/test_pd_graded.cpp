/* command pd/graded through LAMMPS: the node volumes sum to the body's volume, the node
   count of nested zones, the smallest node distance, per-node spacing, horizon and level,
   the values after write_restart/read_restart, a single-level set that is the same model
   as create_atoms's grid under pair_style pd/bond, and a multi-level set refused by the
   state-based pair style (pd/bond on graded sets: test_pair_pd_graded.cpp). (Bad arguments:
   misuse/graded.cases; 1 against 2 ranks: unittest/mpi/test_graded_ranks.cpp.) */

#include "graded_plate.h"
#include "lmp_fixture.h"

#include "lammps.h"
#include "plugin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::kGradedPlate;
using pdtest::kGradedPlateNodes;
using pdtest::kGradedPlateVolume;
using pdtest::property;
using pdtest::run;

namespace {

// a 3D block of three levels
const char *kBlock = R"(
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
region box block -0.01 0.01 0 0.006 0.1 0.104 units box
create_box 1 box
pd/graded 1 0.002 m 3.015 density 2200 region box zone 1 -0.004 0.004 0.002 0.004 INF 0.102 zone 2 -0.002 0.002 0.002 0.003 0.1 0.101
)";
const double kBlockVolume = 0.02 * 0.006 * 0.004;
// 10 x 3 x 2 coarse cells; 4 x 1 x 1 become 8 cells of level 1 each, 4 x 1 x 1 of those
// 8 cells of level 2 each
const long kBlockNodes = 60 + 4 * 7 + 4 * 7;

double sum_of(const std::map<long, double> &m)
{
  double s = 0.0;
  for (const auto &kv : m) s += kv.second;
  return s;
}

double min_distance(LAMMPS *lmp)
{
  const auto x = pdtest::positions(lmp);
  std::vector<std::vector<double>> p;
  for (const auto &kv : x) p.push_back(kv.second);
  double best = 1e300;
  for (size_t i = 0; i < p.size(); i++)
    for (size_t j = i + 1; j < p.size(); j++) {
      const double r2 = std::pow(p[i][0] - p[j][0], 2) + std::pow(p[i][1] - p[j][1], 2) +
                        std::pow(p[i][2] - p[j][2], 2);
      best = std::min(best, r2);
    }
  return std::sqrt(best);
}

class PDgraded : public ::testing::Test {
 protected:
  LAMMPS *lmp = nullptr;
  void SetUp() override { lmp = pdtest::open_lammps(); }
  void TearDown() override { pdtest::close_lammps(lmp); }

  // count, volume, min distance, and each node's spacing, horizon, level and volume
  void expect_graded_set(long nodes, double volume, double dx0, double m, int dim, double h)
  {
    EXPECT_EQ(evaluate(lmp, "atoms"), (double) nodes);
    const auto vfrac = property(lmp, "vfrac");
    const double volume_error = std::fabs(sum_of(vfrac) - volume) / volume;
    EXPECT_LT(volume_error, 1e-12);
    const double dmin = min_distance(lmp);
    const double finest = dx0 / 4;
    EXPECT_GE(dmin, 0.5 * finest);
    const auto dx = property(lmp, "d_pd_dx"), delta = property(lmp, "d_pd_delta"),
               level = property(lmp, "i_pd_level"), mass = property(lmp, "mass");
    for (const auto &kv : dx) {
      const long id = kv.first;
      EXPECT_DOUBLE_EQ(kv.second, dx0 / (1 << (int) level.at(id))) << id;
      EXPECT_DOUBLE_EQ(delta.at(id), m * kv.second) << id;
      EXPECT_NEAR(vfrac.at(id), std::pow(kv.second, dim) * h, 1e-12 * vfrac.at(id)) << id;
    }
    pdtest::report(pdtest::format("%gD: %g nodes, relative volume error %.3g, min distance / "
                                  "finest spacing %.15g",
                                  dim, (double) nodes, volume_error, dmin / finest));
  }
};

}    // namespace

TEST_F(PDgraded, PlateNodesTileTheBodyWithTheirSpacingAndHorizon)
{
  run(lmp, kGradedPlate);
  expect_graded_set(kGradedPlateNodes, kGradedPlateVolume, 0.0025, 4.0, 2, 0.002);
  // the node IDs are 1 .. N, the density is the mass of atom_style peri
  const auto mass = property(lmp, "mass");
  EXPECT_EQ(mass.begin()->first, 1);
  EXPECT_EQ(mass.rbegin()->first, kGradedPlateNodes);
  for (const auto &kv : mass) EXPECT_EQ(kv.second, 2440.0);
}

TEST_F(PDgraded, BlockNodesTileTheBodyWithTheirSpacingAndHorizon)
{
  run(lmp, kBlock);
  expect_graded_set(kBlockNodes, kBlockVolume, 0.002, 3.015, 3, 1.0);
}

// a second body after the first: its IDs follow the largest one, in the same storage fix
TEST_F(PDgraded, SecondBodyGetsTheNextAtomIds)
{
  run(lmp, kGradedPlate);
  const std::string msg = pdtest::error_of(lmp, "pd/graded 1 0.0025 m 4 density 1000 thickness "
                                                "0.002 body -0.05 0.0 0.015 0.025");
  EXPECT_NE(msg.find("the body must lie in the box: y from 0.015 to 0.025"), std::string::npos)
      << msg;
  // the top strip of the plate (4 rows of 40 coarse cells) is made again
  run(lmp, "region top block INF INF 0.01 INF INF INF units box\n"
           "delete_atoms region top compress no");
  const auto before = property(lmp, "mass");
  ASSERT_EQ((long) before.size(), kGradedPlateNodes - 160);
  run(lmp, "pd/graded 1 0.0025 m 4 density 1000 thickness 0.002 body -0.05 0.05 0.01 0.02");
  const auto after = property(lmp, "mass");
  EXPECT_EQ((long) after.size(), kGradedPlateNodes);
  int added = 0;
  for (const auto &kv : after)
    if (!before.count(kv.first)) {
      added++;
      EXPECT_GT(kv.first, before.rbegin()->first);
      EXPECT_EQ(kv.second, 1000.0);
    }
  EXPECT_EQ(added, 160);
  EXPECT_EQ(after.rbegin()->first, before.rbegin()->first + 160);
  EXPECT_LT(std::fabs(sum_of(property(lmp, "vfrac")) - kGradedPlateVolume) / kGradedPlateVolume,
            1e-12);
}

TEST_F(PDgraded, ValuesSurviveWriteRestartAndReadRestart)
{
  run(lmp, kGradedPlate);
  const auto dx = property(lmp, "d_pd_dx"), delta = property(lmp, "d_pd_delta"),
             level = property(lmp, "i_pd_level"), vfrac = property(lmp, "vfrac");
  const auto x0 = pdtest::reference_positions(lmp);
  const std::string file = "test_pd_graded_" + std::to_string(getpid()) + ".restart";
  run(lmp, "write_restart " + file + "\nclear\nread_restart " + file +
               "\nfix PD_GRADED all property/atom d_pd_dx d_pd_delta i_pd_level ghost yes");
  std::remove(file.c_str());
  EXPECT_EQ(property(lmp, "d_pd_dx"), dx);
  EXPECT_EQ(property(lmp, "d_pd_delta"), delta);
  EXPECT_EQ(property(lmp, "i_pd_level"), level);
  EXPECT_EQ(property(lmp, "vfrac"), vfrac);
  EXPECT_EQ(pdtest::reference_positions(lmp), x0);
}

// one level: pd/graded's nodes are create_atoms's grid, node for node and ID for ID, so
// pair_style pd/bond gives the same forces under the same displacement
TEST_F(PDgraded, SingleLevelSetIsTheModelOfCreateAtomsUnderPdBond)
{
  const std::string box = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
region box block 0 5 0 3 -0.125 0.125 units box
create_box 1 box
)";
  const std::string pair = R"(
pair_style pd/bond
pair_coeff 1 1 100.0 0.5 0.75
variable ux atom 0.002*x*x+0.001*y
variable uy atom -0.003*x*y
displace_atoms all move v_ux v_uy 0 units box
run 0
)";
  run(lmp, box +
               "lattice sq 0.25 origin 0.5 0.5 0\ncreate_atoms 1 box\nset group all volume "
               "0.0625\nset group all density 1.0" +
               pair);
  const auto f_lattice = pdtest::forces(lmp);
  const auto x_lattice = pdtest::reference_positions(lmp);
  const double pe_lattice = evaluate(lmp, "pe");
  LAMMPS *graded = pdtest::open_lammps();
  run(graded, box + "pd/graded 1 0.25 m 3 density 1.0 region box" + pair);
  EXPECT_EQ(pdtest::reference_positions(graded), x_lattice);
  const double diff = pdtest::max_relative_difference(f_lattice, pdtest::forces(graded));
  EXPECT_EQ(diff, 0.0);
  EXPECT_EQ(evaluate(graded, "pe"), pe_lattice);
  EXPECT_GT(pe_lattice, 0.0);
  pdtest::report(pdtest::format("single level against create_atoms: %g nodes, max relative "
                                "force difference %.3g",
                                (double) f_lattice.size(), diff));
  pdtest::close_lammps(graded);
}

TEST_F(PDgraded, StateBasedPairRefusesPerNodeHorizons)
{
  run(lmp, kGradedPlate);
  const std::string msg = pdtest::error_of(
      lmp, "pair_style pd/lps model plane/stress thickness 0.002\npair_coeff 1 1 72e9 0.22 3.8 "
           "0.01\nrun 0");
  EXPECT_NE(msg.find("Pair style pd/lps: the node set has per-node horizons of pd/graded"),
            std::string::npos)
      << msg;
}

// the plugin build registers the command too, and the plugin's command makes the same set
TEST(PDgradedPlugin, PluginRegistersAndRunsTheCommand)
{
  ASSERT_GT(strlen(PDFRAC_PLUGIN_PATH), 0u) << "plugin not built";
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, std::string("plugin load ") + PDFRAC_PLUGIN_PATH);
  EXPECT_GE(LAMMPS_NS::plugin_find("command", "pd/graded"), 0);
  run(lmp, kGradedPlate);
  EXPECT_EQ(evaluate(lmp, "atoms"), (double) kGradedPlateNodes);
  EXPECT_LT(std::fabs(sum_of(property(lmp, "vfrac")) - kGradedPlateVolume) / kGradedPlateVolume,
            1e-12);
  pdtest::close_lammps(lmp);
}
