/* PDFRAC core tests: crack tips found in synthetic damage fields with known tips. */

#include "core/crack_tips.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using pdfrac::CrackTipOptions;
using pdfrac::find_crack_tips;
using pdfrac::Point2;

namespace {
constexpr double kH = 1.0e-3;    // node spacing
constexpr double kPi = 3.14159265358979323846;

CrackTipOptions options()
{
  CrackTipOptions o;
  o.spacing = kH;
  o.gap = 2.0 * kH;
  o.min_branch = 4.0 * kH;
  return o;
}

// cracked nodes of a straight band, two nodes wide, from a to b (grid nodes near the line)
void band(std::vector<Point2> &p, double x0, double y0, double x1, double y1)
{
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = (int) std::ceil(len / (0.5 * kH));
  for (int k = 0; k <= n; k++) {
    const double t = (double) k / n;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    // the grid nodes around the line: centres at (i + 1/2) h
    const double gx = (std::floor(x / kH) + 0.5) * kH;
    const double gy = (std::floor(y / kH) + 0.5) * kH;
    p.push_back({gx, gy});
    p.push_back({gx, gy - kH});
  }
}
}    // namespace

TEST(CrackTips, StraightCrackHasOneTipAtItsEnd)
{
  std::vector<Point2> p;
  band(p, 0.0, 0.0, 0.03, 0.0);
  const auto r = find_crack_tips(p, options());
  ASSERT_EQ(r.tips.size(), 1u);
  EXPECT_NEAR(r.tips[0].x, 0.03, 1.5 * kH);
  EXPECT_NEAR(r.tips[0].y, 0.0, 1.0 * kH);
  EXPECT_NEAR(r.length, 0.03, 2.0 * kH);
  EXPECT_FALSE(r.branched);
  EXPECT_EQ(r.leading, 0);
}

TEST(CrackTips, SymmetricBranchGivesTwoTipsThePointAndTheAngle)
{
  // stem to x = 20 mm, then two branches at +-15 degrees for 30 mm
  std::vector<Point2> p;
  band(p, 0.0, 0.0, 0.02, 0.0);
  const double th = 15.0 * kPi / 180.0, L = 0.03;
  band(p, 0.02, 0.0, 0.02 + L * std::cos(th), L * std::sin(th));
  band(p, 0.02, 0.0, 0.02 + L * std::cos(th), -L * std::sin(th));
  const auto r = find_crack_tips(p, options());
  ASSERT_EQ(r.tips.size(), 2u);
  EXPECT_NEAR(r.tips[0].x, 0.02 + L * std::cos(th), 1.5 * kH);
  EXPECT_NEAR(r.tips[0].y, -L * std::sin(th), 1.5 * kH);
  EXPECT_NEAR(r.tips[1].y, L * std::sin(th), 1.5 * kH);
  ASSERT_TRUE(r.branched);
  // the bands overlap for a few spacings past the fork: the fork is where the lines fitted
  // through the two branches meet
  EXPECT_NEAR(r.branch_x, 0.02, 2.0 * kH);
  EXPECT_NEAR(r.branch_y, 0.0, 1.0 * kH);
  EXPECT_NEAR(r.branch_angle, 30.0, 3.0);
  // the path through the run centres zigzags by up to half a spacing: a few % longer
  EXPECT_NEAR(r.length, 0.02 + 2.0 * L, 0.06 * (0.02 + 2.0 * L));
}

TEST(CrackTips, ShortSideCrackAndIsolatedDamageAreIgnored)
{
  std::vector<Point2> p;
  band(p, 0.0, 0.0, 0.03, 0.0);
  band(p, 0.01, 0.0, 0.0115, 0.002);    // a 2.5 mm stub
  p.push_back({0.02, 0.015});           // damage far from the crack
  p.push_back({-0.01, 0.0});            // behind the seed
  const auto r = find_crack_tips(p, options());
  ASSERT_EQ(r.tips.size(), 1u);
  EXPECT_NEAR(r.tips[0].x, 0.03, 1.5 * kH);
  EXPECT_FALSE(r.branched);
}

TEST(CrackTips, DirectionAndOrderOfNodesDoNotMatter)
{
  // a crack growing towards -y from (5 mm, 40 mm) to y = 10 mm: a band along x, turned
  std::vector<Point2> q, down;
  band(q, 0.0, 0.0, 0.03, 0.0);
  for (const auto &a : q) down.push_back({a.y + 0.005, 0.04 - a.x});
  CrackTipOptions o = options();
  o.axis = 1;
  o.sign = -1;
  o.seed_x = 0.005;
  o.seed_y = 0.04;
  const auto r1 = find_crack_tips(down, o);
  std::mt19937 gen(3);
  std::shuffle(down.begin(), down.end(), gen);
  const auto r2 = find_crack_tips(down, o);
  ASSERT_EQ(r1.tips.size(), 1u);
  ASSERT_EQ(r2.tips.size(), 1u);
  EXPECT_NEAR(r1.tips[0].y, 0.01, 1.5 * kH);
  EXPECT_NEAR(r1.tips[0].x, 0.005, 1.0 * kH);
  EXPECT_EQ(r1.tips[0].x, r2.tips[0].x);
  EXPECT_EQ(r1.tips[0].y, r2.tips[0].y);
  EXPECT_EQ(r1.length, r2.length);
}

TEST(CrackTips, NoCrackedNodeNearTheSeedMeansNoCrack)
{
  std::vector<Point2> p;
  band(p, 0.02, 0.0, 0.03, 0.0);    // starts 20 mm ahead of the seed
  const auto r = find_crack_tips(p, options());
  EXPECT_TRUE(r.tips.empty());
  EXPECT_EQ(r.length, 0.0);
}

namespace {
// every coordinate moved by a few units of round-off, as on another number of ranks
std::vector<Point2> with_round_off(std::vector<Point2> p, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> ulps(-4, 4);
  for (auto &a : p) {
    a.x *= 1.0 + 2.2e-16 * ulps(gen);
    a.y *= 1.0 + 2.2e-16 * ulps(gen);
  }
  return p;
}
}    // namespace

TEST(CrackTips, RoundOffDoesNotPickTheSideOfAMirrorSymmetricCrack)
{
  // the band's nodes are mirror images across y = 0: which of two mirror nodes is further
  // along is round-off, so the tip lies between them; the leading one of two mirror branches
  // is the first across
  std::vector<Point2> straight, branched;
  band(straight, 0.0, 0.0, 0.03, 0.0);
  band(branched, 0.0, 0.0, 0.02, 0.0);
  const double th = 20.0 * kPi / 180.0, L = 0.02;
  band(branched, 0.02, 0.0, 0.02 + L * std::cos(th), L * std::sin(th));
  band(branched, 0.02, 0.0, 0.02 + L * std::cos(th), -L * std::sin(th));
  // the lower branch's band is the upper's mirror image only up to the grid: mirror it
  std::vector<Point2> mirrored;
  for (const auto &a : branched)
    if (a.y > 0.0) {
      mirrored.push_back(a);
      mirrored.push_back({a.x, -a.y});
    }
  const auto o = options();
  for (const auto *nodes : {&straight, &mirrored}) {
    const auto exact = find_crack_tips(*nodes, o);
    ASSERT_FALSE(exact.tips.empty());
    EXPECT_EQ(exact.leading, 0);
    if (nodes == &straight) EXPECT_NEAR(exact.tips[0].y, 0.0, 1e-15);
    for (unsigned seed = 1; seed <= 20; seed++) {
      const auto r = find_crack_tips(with_round_off(*nodes, seed), o);
      ASSERT_EQ(r.tips.size(), exact.tips.size()) << "seed " << seed;
      EXPECT_EQ(r.leading, exact.leading) << "seed " << seed;
      for (size_t k = 0; k < r.tips.size(); k++) {
        EXPECT_NEAR(r.tips[k].x, exact.tips[k].x, 1e-12 * kH) << "seed " << seed;
        EXPECT_NEAR(r.tips[k].y, exact.tips[k].y, 1e-12 * kH) << "seed " << seed;
      }
      EXPECT_NEAR(r.length, exact.length, 1e-12 * kH);
      EXPECT_EQ(r.branched, exact.branched);
      EXPECT_NEAR(r.branch_x, exact.branch_x, 1e-9 * kH);
      EXPECT_NEAR(r.branch_y, exact.branch_y, 1e-9 * kH);
    }
  }
}

TEST(CrackTips, OfTwoMirrorStubsTheOneOnTheLeadingSideStays)
{
  // a fork whose two mirror branches are first shorter than min_branch (one is pruned) and
  // then longer (both are tips): the tip that stays while they are short is on the side of
  // the leading tip once they are long, so that the leading tip does not jump across
  const auto o = options();
  for (const double length : {0.003, 0.012}) {
    std::vector<Point2> upper;
    band(upper, 0.0, 0.0, 0.02, 0.0);
    const double th = 45.0 * kPi / 180.0;
    band(upper, 0.02, 0.0, 0.02 + length * std::cos(th), length * std::sin(th));
    std::vector<Point2> nodes;
    for (const auto &a : upper)
      if (a.y > 0.0) {
        nodes.push_back(a);
        nodes.push_back({a.x, -a.y});
      }
    for (unsigned seed = 0; seed <= 10; seed++) {
      const auto r = find_crack_tips(seed ? with_round_off(nodes, seed) : nodes, o);
      ASSERT_EQ(r.tips.size(), length < o.min_branch ? 1u : 2u) << "seed " << seed;
      ASSERT_EQ(r.leading, 0);
      EXPECT_LT(r.tips[0].y, -0.5 * kH) << "branches " << length << " m, seed " << seed;
      EXPECT_NEAR(r.tips[0].x, 0.02 + length * std::cos(th), 1.5 * kH);
    }
  }
}

TEST(CrackTips, OfTwoShortBranchesTheLongerStays)
{
  // a crack turning by 45 degrees 1 mm before its straight end: both ends are shorter than
  // min_branch past the fork; the turned one, 3 mm long, is the crack, the 1 mm end the stub
  std::vector<Point2> p;
  band(p, 0.0, 0.0, 0.03, 0.0);
  const double th = 45.0 * kPi / 180.0;
  band(p, 0.029, 0.0, 0.029 + 0.003 * std::cos(th), 0.003 * std::sin(th));
  const auto r = find_crack_tips(p, options());
  ASSERT_EQ(r.tips.size(), 1u);
  EXPECT_NEAR(r.tips[0].x, 0.029 + 0.003 * std::cos(th), 1.5 * kH);
  EXPECT_NEAR(r.tips[0].y, 0.003 * std::sin(th), 1.5 * kH);
}
