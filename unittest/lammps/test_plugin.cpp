/* the package built as a plugin loads into a PLUGIN-enabled LAMMPS and its pair style
   computes the same two-node force as the analytic value */

#include "lmp_fixture.h"

#include "atom.h"
#include "force.h"
#include "lammps.h"
#include "pair.h"
#include "plugin.h"

#include <gtest/gtest.h>

#include <cstring>

TEST(Plugin, LoadsAndRegistersAllStyles)
{
  ASSERT_GT(strlen(PDFRAC_PLUGIN_PATH), 0u) << "plugin not built";
  auto lmp = pdtest::open_lammps();
  pdtest::run(lmp, std::string("plugin load ") + PDFRAC_PLUGIN_PATH);
  EXPECT_GE(LAMMPS_NS::plugin_find("pair", "pd/bond"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("fix", "PD_FAMILY"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("fix", "pd/precrack"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("fix", "pd/nofail"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("compute", "pd/damage/atom"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("compute", "pd/bonds"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("compute", "pd/bonds/atom"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("command", "pd/graded"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("compute", "pd/energy/atom"), 0);
  EXPECT_GE(LAMMPS_NS::plugin_find("compute", "pd/cracktip"), 0);

  pdtest::run(lmp, R"(
units si
boundary f f f
atom_style peri
atom_modify map array
region box block -1 2 -1 1 -1 1 units box
create_box 1 box
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 0.8 0.0 0.0 units box
set group all volume 0.002
set group all density 1000.0
pair_style pd/bond volume full
pair_coeff * * raw 5.0e4 1.0 0.01
compute dmg all pd/damage/atom
run 0
group two id 2
displace_atoms two move 0.0032 0 0 units box
run 0
)");
  // the pair in use is the plugin's: its creator lives in the plugin's library
  const int idx = LAMMPS_NS::plugin_find("pair", "pd/bond");
  ASSERT_GE(idx, 0);
  EXPECT_NE(lmp->force->pair, nullptr);
  auto f = pdtest::forces(lmp);
  EXPECT_NEAR(f[1][0], 5.0e4 * 0.004 * 0.002, 1e-12);
  auto dmg = pdtest::per_atom_compute(lmp, "dmg");
  EXPECT_EQ(dmg[1], 0.0);
  pdtest::close_lammps(lmp);
}

// a plugin built for another LAMMPS version stops the deck at `plugin load` with an ERROR that
// names both versions (LAMMPS itself would only log a failed open, or run another layout)
TEST(Plugin, BuiltForAnotherVersionIsAnError)
{
  ASSERT_GT(strlen(PDFRAC_FOREIGN_PLUGIN_PATH), 0u) << "test loader not built";
  auto lmp = pdtest::open_lammps();
  const int plugins_before = LAMMPS_NS::plugin_get_num_plugins();
  const std::string message =
      pdtest::error_of(lmp, std::string("plugin load ") + PDFRAC_FOREIGN_PLUGIN_PATH);
  const int host = LAMMPS_VERSION_NUMBER, claimed = host - 10000;
  EXPECT_NE(message.find("built for LAMMPS"), std::string::npos) << message;
  EXPECT_NE(message.find(std::to_string(claimed)), std::string::npos) << message;
  EXPECT_NE(message.find("this LAMMPS " + std::string(lmp->version)), std::string::npos) << message;
  EXPECT_NE(message.find(std::to_string(host)), std::string::npos) << message;
  // and nothing was registered
  EXPECT_EQ(LAMMPS_NS::plugin_get_num_plugins(), plugins_before);
  pdtest::close_lammps(lmp);
}
