/* PDFRAC tests: compute pd/cracktip on a growing crack, against the damage field itself. */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {
// a glass plate, 50 mm x 20 mm, with a pre-crack from the left edge to x = 20.1 mm,
// pulled apart by 3 MPa: a crack runs along y = 10 mm towards +x, then branches
const char *kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 100 0 40 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.01 0.0201 0.01
region top block INF INF 39 40 INF INF
region bottom block INF INF 0 1 INF INF
group top region top
group bottom region bottom
region edges block INF INF 3 37 INF INF side out
group edges region edges
fix keep edges pd/nofail
fix pull_top top addforce 0.0 0.6e10 0.0
fix pull_bottom bottom addforce 0.0 -0.6e10 0.0
fix nve all nve
timestep 5.0e-8
compute dmg all pd/damage/atom
compute tips all pd/cracktip seed 0.0201 0.01 window 2.0e-6
variable tipx atom "(c_dmg>=0.35)*(abs(y-0.01)<0.004)*x"
compute far all reduce max v_tipx
thermo_style custom step time c_tips[1] c_tips[3] c_tips[4] c_tips[5] c_far c_tips[1][2]
thermo 50
)";
}    // namespace

TEST(CrackTip, FollowsTheCrackAndFindsItsBranching)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kPlate);
  double last_x = 0.0201, t_start = -1.0, x_start = 0.0, t_end = 0.0, x_end = 0.0;
  int straight = 0, branched = 0;
  for (int k = 0; k < 60; k++) {
    run(lmp, "run 20");
    const double tips = evaluate(lmp, "c_tips[1]");
    const double x = evaluate(lmp, "c_tips[3]"), y = evaluate(lmp, "c_tips[4]");
    const double far = evaluate(lmp, "c_far");
    const double t = evaluate(lmp, "time");
    if (far <= 0.0206) continue;    // not started yet
    if (k % 10 == 0)
      report(format("t = %.3g us: %.0f tip(s), leading tip (%.5g, %.5g) m, farthest cracked "
                    "node near the crack line x = %.5g m",
                    t * 1e6, tips, x, y, far));
    if (evaluate(lmp, "c_tips[7]") > 0.0) {
      branched++;
      continue;
    }
    // one crack: its tip is its farthest cracked node
    straight++;
    EXPECT_EQ(tips, 1.0);
    EXPECT_NEAR(x, far, 1e-12);
    EXPECT_NEAR(y, 0.01, 0.002);
    // (nodes move by the elastic displacement, far below a spacing)
    EXPECT_GE(x, last_x - 1e-5) << "the tip does not move back";
    last_x = x;
    if (t_start < 0.0) {
      t_start = t;
      x_start = x;
    }
    t_end = t;
    x_end = x;
  }
  ASSERT_GT(straight, 3) << "the crack must grow before it branches";
  const double mean_speed = (x_end - x_start) / (t_end - t_start);
  report(format("before branching: mean tip speed %.4g m/s from x = %.4g to %.4g m; largest "
                "over 2 us %.4g m/s",
                mean_speed, x_start, x_end, evaluate(lmp, "c_tips[6]")));
  EXPECT_GT(x_end - x_start, 0.004);
  // the leading tip's speed over 2 us stays below the Rayleigh speed too
  EXPECT_LT(evaluate(lmp, "c_tips[6]"), 3100.0);
  // below the Rayleigh speed of the glass (c_R ~ 0.93 sqrt(G/rho) = 3.1 km/s, nu = 1/3)
  EXPECT_GT(mean_speed, 100.0);
  EXPECT_LT(mean_speed, 3100.0);

  // branching: two tips, at the branching time, point and angle of the compute
  ASSERT_GT(branched, 3) << "this crack branches";
  const double tb = evaluate(lmp, "c_tips[7]"), bx = evaluate(lmp, "c_tips[8]");
  const double by = evaluate(lmp, "c_tips[9]"), angle = evaluate(lmp, "c_tips[10]");
  report(format("branching at t = %.3g us at (%.4g, %.4g) m, angle %.3g degrees; %.0f tips at "
                "the end",
                tb * 1e6, bx, by, angle, evaluate(lmp, "c_tips[1]")));
  EXPECT_GE(evaluate(lmp, "c_tips[1]"), 2.0);
  EXPECT_GT(bx, x_start);
  EXPECT_LT(bx, 0.045);
  EXPECT_NEAR(by, 0.01, 0.002);
  EXPECT_GT(angle, 10.0);
  EXPECT_LT(angle, 120.0);
  EXPECT_GT(tb, t_end - 1e-9);
  // the tips of the array lie on both sides of the crack line
  EXPECT_LT(evaluate(lmp, "c_tips[1][2]"), 0.01);
  pdtest::close_lammps(lmp);
}

TEST(CrackTip, BadInputIsNamed)
{
  const std::string base = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005
region plate block 0 10 0 10 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
)";
  struct Case {
    const char *command, *expected;
  } cases[] = {
      {"compute t all pd/cracktip", "'seed x y' (where the crack starts) is required"},
      {"compute t all pd/cracktip seed 0", "'seed' needs 2 values"},
      {"compute t all pd/cracktip seed 0 0 threshold 1.5", "threshold must be in (0,1]"},
      {"compute t all pd/cracktip seed 0 0 direction z", "unknown direction 'z'"},
      {"compute t all pd/cracktip seed 0 0 spacing -1", "spacing must be > 0"},
      {"compute t all pd/cracktip seed 0 0 maxtips 0", "maxtips must be >= 1"},
      {"compute t all pd/cracktip seed 0 0 window -1", "window must be >= 0"},
      {"compute t all pd/cracktip seed 0 0 bogus 1", "unknown keyword 'bogus'"},
  };
  for (const auto &c : cases) {
    LAMMPS *lmp = pdtest::open_lammps();
    const std::string msg = pdtest::error_of(lmp, base + c.command);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.command << ": " << msg;
    EXPECT_NE(msg.find("pd/cracktip"), std::string::npos) << msg;
    pdtest::close_lammps(lmp);
  }
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg = pdtest::error_of(
      lmp, "units si\ndimension 3\natom_style peri\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
           "compute t all pd/cracktip seed 0 0");
  EXPECT_NE(msg.find("dimension 2 only"), std::string::npos) << msg;
  pdtest::close_lammps(lmp);
}
