/* PDFRAC tests: compute pd/cracktip on a growing crack, against the damage field itself. */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {
// a glass plate, 50 mm x 20 mm, with a pre-crack from the left edge to x = 20.1 mm,
// pulled apart by 3 MPa: a crack runs along y = 10 mm towards +x, then branches. The
// compute is invoked every 20 steps (1 us) only (thermo 0: first and last step of each
// run), and its window of 1.5 us then spans exactly two invocations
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
compute tips all pd/cracktip seed 0.0201 0.01 window 1.5e-6
variable tipx atom "(c_dmg>=0.35)*(abs(y-0.01)<0.004)*x"
compute far all reduce max v_tipx
thermo_style custom step time c_tips[1] c_tips[3] c_tips[4] c_tips[5] c_far c_tips[1][2]
thermo 0
)";

// the Rayleigh speed of the plane-stress bond-based solid (nu = 1/3): the root of
// (2 - k^2)^2 = 4 sqrt(1 - k^2 cs^2/cp^2) sqrt(1 - k^2), k = cR/cs, by bisection
double rayleigh_speed(double E, double rho)
{
  const double nu = 1.0 / 3.0, mu = E / (2.0 * (1.0 + nu));
  const double cs = std::sqrt(mu / rho), cp = std::sqrt(E / ((1.0 - nu * nu) * rho));
  auto f = [&](double k) {
    return (2.0 - k * k) * (2.0 - k * k) -
           4.0 * std::sqrt(1.0 - k * k * cs * cs / (cp * cp)) * std::sqrt(1.0 - k * k);
  };
  double lo = 0.5, hi = 0.999;
  for (int it = 0; it < 100; it++) {
    const double mid = 0.5 * (lo + hi);
    (f(lo) * f(mid) <= 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi) * cs;
}

// the tip of a straight crack from the damage field, done here: the cracked nodes
// (damage >= 0.35) near the crack line, the furthest along x (current positions), and the
// middle of those as far as it within 1e-7 spacings (the two faces of the pre-crack)
struct Tip {
  double t, x, y;
  bool started, branched;
  bool one_line;    // the front nodes lie on the two faces of one line (not splitting)
};
Tip straight_tip(LAMMPS *lmp)
{
  const auto d = pdtest::per_atom_compute(lmp, "dmg");
  const auto x = pdtest::positions(lmp);
  const double tie = 1.0e-7 * 0.0005;
  double far = -1e300;
  for (const auto &kv : d)
    if (kv.second >= 0.35 && std::fabs(x.at(kv.first)[1] - 0.01) < 0.004)
      far = std::max(far, x.at(kv.first)[0]);
  double ysum = 0.0, ylo = 1e300, yhi = -1e300;
  int n = 0;
  for (const auto &kv : d) {
    const double *p = x.at(kv.first).data();
    if (kv.second >= 0.35 && std::fabs(p[1] - 0.01) < 0.004 && p[0] >= far - tie) {
      ysum += p[1];
      n++;
    }
    // the cracked nodes of the front column, within half a spacing
    if (kv.second >= 0.35 && std::fabs(p[1] - 0.01) < 0.004 && p[0] >= far - 0.25e-3) {
      ylo = std::min(ylo, p[1]);
      yhi = std::max(yhi, p[1]);
    }
  }
  return {evaluate(lmp, "time"), far, ysum / n, far > 0.0206, false, yhi - ylo < 0.75e-3};
}
}    // namespace

// The crack of the plate, every microsecond, against the damage field itself. While it is
// straight: one tip, the furthest cracked node, moving forward, where this test finds it
// (the front column holds the two faces of one line); the compute's leading-tip speed over
// its window equals the distance that tip moved over the last two microseconds divided by
// their time (measured: equal, 6 speeds; bound 1e-9). The crack runs at 1375 m/s (x from
// 20.75 to 31.75 mm in 8 us), 0.45 of the Rayleigh speed of the model (3058 m/s); the
// fastest tip 2000 m/s (0.65 c_R). The run is deterministic: the same on 1 to 4 MPI ranks,
// and (with the compute every 2.5 us as well, before this test's schedule) with LAMMPS
// 29 Sep 2021, 4 Feb 2025 and 4 Jul 2026 (all values to their printed digits), so the
// bounds are a margin over the discretisation: the mean speed to 10 % (one spacing of 22
// crossed, and one microsecond of 8, at either end), every speed below c_R. It branches
// at t = 13 us (the invocation after the last straight one) at (25.9, 10.0) mm at 41.1
// degrees: bound +-3 degrees, what moving one node of each branch's fit across by a
// spacing (0.5 mm over the branches' ~20 mm, 1.4 degrees each) changes, +-1.5 mm for the
// point (3 spacings).
TEST(CrackTip, FollowsTheCrackAndFindsItsBranching)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kPlate);
  const double c_r = rayleigh_speed(72.0e9, 2440.0);
  double last_x = 0.0201, t_start = -1.0, x_start = 0.0, t_end = 0.0, x_end = 0.0;
  double worst = 0.0, fastest = 0.0;
  int straight = 0, branched = 0, speeds = 0;
  std::vector<Tip> history;
  for (int k = 0; k < 60; k++) {
    run(lmp, "run 20");
    const double tips = evaluate(lmp, "c_tips[1]");
    const double x = evaluate(lmp, "c_tips[3]"), y = evaluate(lmp, "c_tips[4]");
    const double far = evaluate(lmp, "c_far");
    const double t = evaluate(lmp, "time");
    Tip mine = straight_tip(lmp);
    mine.branched = evaluate(lmp, "c_tips[7]") > 0.0;
    history.push_back(mine);
    if (k % 10 == 0)
      report(format("t = %.3g us: %.0f tip(s), leading tip (%.5g, %.5g) m, farthest cracked "
                    "node near the crack line x = %.5g m",
                    t * 1e6, tips, x, y, far));
    if (mine.branched) {
      branched++;
      continue;
    }
    // not started yet: the pre-crack's nodes lie behind the seed, the compute sees no tip
    if (far <= 0.0206) continue;
    // one crack: its tip is its farthest cracked node
    EXPECT_EQ(tips, 1.0);
    EXPECT_NEAR(x, far, 1e-12);
    EXPECT_NEAR(y, 0.01, 0.002);
    // where the front column holds the two faces of one line (not where it splits, before
    // the compute calls it a branching): the tip found here, and the speed over the window
    // from the tip of two invocations ago
    if (mine.one_line) {
      EXPECT_NEAR(x, mine.x, 1e-12);
      EXPECT_NEAR(y, mine.y, 1e-12) << "t = " << t;
    }
    const Tip *then = k >= 2 ? &history[k - 2] : nullptr;
    if (mine.one_line && then && then->started && !then->branched && then->one_line) {
      const double v = std::hypot(mine.x - then->x, mine.y - then->y) / (mine.t - then->t);
      const double theirs = evaluate(lmp, "c_tips[5]");
      worst = std::max(worst, std::fabs(theirs - v) / std::max(v, 1.0));
      EXPECT_NEAR(theirs, v, 1e-9 * std::max(v, 1.0)) << "t = " << t;
      fastest = std::max(fastest, v);
      speeds++;
    }
    straight++;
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
  report(format("before branching: mean tip speed %.4g m/s (%.3f c_R, c_R = %.4g m/s) from x = "
                "%.4g to %.4g m",
                mean_speed, mean_speed / c_r, c_r, x_start, x_end) +
         format("; over the window: %g speeds as found here to %.2g, the fastest %.4g m/s; "
                "largest of the compute %.4g m/s",
                speeds, worst, fastest, evaluate(lmp, "c_tips[6]")));
  EXPECT_GT(speeds, 5);
  EXPECT_GT(x_end - x_start, 0.004);
  EXPECT_NEAR(mean_speed / 1375.0, 1.0, 0.10);
  EXPECT_LT(mean_speed, c_r);
  // the largest leading-tip speed of the run: at least the fastest straight one, below c_R
  EXPECT_GE(evaluate(lmp, "c_tips[6]"), fastest * (1.0 - 1e-12));
  EXPECT_LT(evaluate(lmp, "c_tips[6]"), c_r);

  // branching: two tips, at the branching time, point and angle of the compute
  ASSERT_GT(branched, 3) << "this crack branches";
  const double tb = evaluate(lmp, "c_tips[7]"), bx = evaluate(lmp, "c_tips[8]");
  const double by = evaluate(lmp, "c_tips[9]"), angle = evaluate(lmp, "c_tips[10]");
  report(format("branching at t = %.3g us at (%.4g, %.4g) m, angle %.3g degrees; %.0f tips at "
                "the end",
                tb * 1e6, bx, by, angle, evaluate(lmp, "c_tips[1]")));
  EXPECT_GE(evaluate(lmp, "c_tips[1]"), 2.0);
  EXPECT_NEAR(bx, 0.0259, 0.0015);
  EXPECT_NEAR(by, 0.01, 0.0015);
  EXPECT_NEAR(angle, 41.1, 3.0);
  // the first invocation that saw two branches, one microsecond after the last straight one
  EXPECT_GT(tb, t_end - 1e-9);
  EXPECT_LT(tb, t_end + 1.0e-6 + 1e-9);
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
