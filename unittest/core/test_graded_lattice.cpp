/* graded node sets: the nodes tile the body (volumes sum to its volume, every point of a
   random sample lies in exactly one node's cell), no two nodes closer than the finest
   spacing, counts against the closed form of nested zones, sub-boxes that see each node
   once with the same index, and bad zones rejected with a message naming them */

#include "core/graded_lattice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using pdfrac::GradedBox;
using pdfrac::GradedLattice;
using pdfrac::GradedNode;
using pdfrac::GradedZone;

namespace {

GradedBox box(double xlo, double xhi, double ylo, double yhi, double zlo = 0.0, double zhi = 0.0)
{
  GradedBox b;
  b.lo[0] = xlo, b.hi[0] = xhi, b.lo[1] = ylo, b.hi[1] = yhi, b.lo[2] = zlo, b.hi[2] = zhi;
  return b;
}

GradedZone zone(int level, const GradedBox &b)
{
  GradedZone z;
  z.level = level;
  z.box = b;
  return z;
}

double volume_of(const GradedBox &b, int dim)
{
  double v = 1.0;
  for (int a = 0; a < dim; a++) v *= b.hi[a] - b.lo[a];
  return v;
}

// closed form for one zone per level, each nested in the one before and on its grid: every
// cell of level k - 1 in zone k becomes 2^d cells, 2^d - 1 more nodes
long long nested_count(const GradedBox &body, double dx0, const std::vector<GradedZone> &zones,
                       int dim)
{
  double n = std::round(volume_of(body, dim) / std::pow(dx0, dim));
  for (const auto &z : zones) {
    const double cell = std::pow(std::ldexp(dx0, -(z.level - 1)), dim);
    n += ((1 << dim) - 1) * std::round(volume_of(z.box, dim) / cell);
  }
  return (long long) n;
}

// the smallest distance between two nodes (all pairs)
double min_distance(const std::vector<GradedNode> &nodes)
{
  double best = 1e300;
  for (size_t i = 0; i < nodes.size(); i++)
    for (size_t j = i + 1; j < nodes.size(); j++) {
      double r2 = 0.0;
      for (int a = 0; a < 3; a++) r2 += std::pow(nodes[i].x[a] - nodes[j].x[a], 2);
      best = std::min(best, r2);
    }
  return std::sqrt(best);
}

// how many nodes' cells (centre +- dx/2, half-open) hold each point of a random sample:
// the largest and smallest count
std::pair<int, int> cover_counts(const std::vector<GradedNode> &nodes, const GradedBox &body,
                                 int dim, int samples)
{
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int most = 0, least = 1 << 30;
  for (int s = 0; s < samples; s++) {
    double p[3];
    for (int a = 0; a < dim; a++) p[a] = body.lo[a] + u(gen) * (body.hi[a] - body.lo[a]);
    int count = 0;
    for (const auto &n : nodes) {
      bool in = true;
      for (int a = 0; a < dim; a++)
        in = in && p[a] >= n.x[a] - 0.5 * n.dx && p[a] < n.x[a] + 0.5 * n.dx;
      count += in;
    }
    most = std::max(most, count);
    least = std::min(least, count);
  }
  return {least, most};
}

std::string message_of(int dim, const GradedBox &body, double dx0,
                       const std::vector<GradedZone> &zones)
{
  try {
    GradedLattice lattice(dim, body, dx0, zones);
  } catch (std::invalid_argument &e) {
    return e.what();
  }
  return "";
}

// the four properties of a tiling, with the measured values printed
void expect_tiling(int dim, const GradedBox &body, double dx0, const std::vector<GradedZone> &zones,
                   long long expected_count)
{
  GradedLattice lattice(dim, body, dx0, zones);
  const auto nodes = lattice.nodes();
  ASSERT_EQ((long long) nodes.size(), lattice.count());
  EXPECT_EQ(lattice.count(), expected_count);
  double sum = 0.0;
  for (const auto &n : nodes) sum += n.volume;
  const double volume_error = std::fabs(sum - lattice.body_volume()) / lattice.body_volume();
  EXPECT_LT(volume_error, 1e-12);
  const double finest = lattice.spacing(lattice.max_level());
  const double dmin = min_distance(nodes);
  EXPECT_GE(dmin, 0.5 * finest);
  EXPECT_NEAR(dmin, finest, 1e-9 * finest);
  const auto cover = cover_counts(nodes, body, dim, 3000);
  EXPECT_EQ(cover.first, 1);
  EXPECT_EQ(cover.second, 1);
  for (size_t i = 0; i < nodes.size(); i++) EXPECT_EQ(nodes[i].index, (long long) i);
  printf("[ measured ] %dD, %d levels: %lld nodes, volume error %.3g, min distance / finest "
         "spacing %.15g\n",
         dim, lattice.max_level() + 1, lattice.count(), volume_error, dmin / finest);
}

}    // namespace

TEST(PDgradedLattice, TwoLevels2DTileTheBody)
{
  const auto body = box(0, 4, 0, 2);
  const std::vector<GradedZone> zones = {zone(1, box(1, 2, 0.5, 1.5))};
  EXPECT_EQ(nested_count(body, 0.25, zones, 2), 176);
  expect_tiling(2, body, 0.25, zones, 176);
}

TEST(PDgradedLattice, ThreeLevels2DTileTheBody)
{
  const auto body = box(0, 4, 0, 2);
  const std::vector<GradedZone> zones = {zone(1, box(1, 2, 0.5, 1.5)),
                                         zone(2, box(1.25, 1.75, 0.75, 1.25))};
  expect_tiling(2, body, 0.25, zones, nested_count(body, 0.25, zones, 2));
}

TEST(PDgradedLattice, TwoAndThreeLevels3DTileTheBody)
{
  const auto body = box(0, 2, 0, 1, 0, 1);
  std::vector<GradedZone> zones = {zone(1, box(0.5, 1.5, 0.25, 0.75, 0.25, 0.75))};
  expect_tiling(3, body, 0.25, zones, 128 + 16 * 7);
  zones.push_back(zone(2, box(0.75, 1.25, 0.375, 0.625, 0.375, 0.625)));
  expect_tiling(3, body, 0.25, zones, 128 + 16 * 7 + 16 * 7);
}

// decimal inputs that are not binary fractions: the volumes still sum to round-off
TEST(PDgradedLattice, DecimalBodyAndZonesTileToRoundOff)
{
  const auto body = box(-0.05, 0.05, -0.02, 0.02);
  const std::vector<GradedZone> zones = {zone(1, box(-0.01, 0.03, -0.005, 0.005)),
                                         zone(2, box(0.0, 0.02, -0.0025, 0.0025))};
  expect_tiling(2, body, 0.0025, zones, nested_count(body, 0.0025, zones, 2));
  const auto body3 = box(-0.01, 0.01, 0.0, 0.006, 0.1, 0.104);
  expect_tiling(3, body3, 0.002, {zone(1, box(-0.004, 0.004, 0.002, 0.004, 0.1, 0.102))},
                60 + 4 * 7);
}

// two zones of one level that overlap refine their union once
TEST(PDgradedLattice, OverlappingZonesOfOneLevelRefineTheirUnion)
{
  const auto body = box(0, 2, 0, 1);
  expect_tiling(2, body, 0.25, {zone(1, box(0, 1, 0, 1)), zone(1, box(0.5, 1.5, 0, 1))},
                32 + 24 * 3);
}

TEST(PDgradedLattice, LevelCountsAndSpacings)
{
  GradedLattice lattice(2, box(0, 4, 0, 2), 0.25,
                        {zone(1, box(1, 2, 0.5, 1.5)), zone(2, box(1.25, 1.75, 0.75, 1.25))});
  EXPECT_EQ(lattice.max_level(), 2);
  EXPECT_EQ(lattice.count_at_level(0), 128 - 16);
  EXPECT_EQ(lattice.count_at_level(1), 64 - 16);
  EXPECT_EQ(lattice.count_at_level(2), 64);
  EXPECT_DOUBLE_EQ(lattice.spacing(2), 0.0625);
  for (const auto &n : lattice.nodes()) {
    EXPECT_DOUBLE_EQ(n.dx, 0.25 / (1 << n.level));
    EXPECT_DOUBLE_EQ(n.volume, n.dx * n.dx);
  }
}

// sub-boxes that tile space (as MPI sub-domains do) see each node once, with its index
TEST(PDgradedLattice, SubBoxesSeeEachNodeOnceWithItsGlobalIndex)
{
  GradedLattice lattice(3, box(0, 2, 0, 1, 0, 1), 0.25,
                        {zone(1, box(0.5, 1.5, 0.25, 0.75, 0.25, 0.75)),
                         zone(2, box(0.75, 1.25, 0.375, 0.625, 0.375, 0.625))});
  const auto all = lattice.nodes();
  const double cuts[3][3] = {{-1, 0.9, 3}, {-1, 0.5, 3}, {-1, 0.4375, 3}};
  std::vector<int> seen(all.size(), 0);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) {
        const double lo[3] = {cuts[0][i], cuts[1][j], cuts[2][k]};
        const double hi[3] = {cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]};
        lattice.visit(lo, hi, [&](const GradedNode &n) {
          seen[n.index]++;
          for (int a = 0; a < 3; a++) {
            EXPECT_EQ(n.x[a], all[n.index].x[a]);
            EXPECT_TRUE(n.x[a] >= lo[a] && n.x[a] < hi[a]);
          }
        });
      }
  EXPECT_EQ(*std::min_element(seen.begin(), seen.end()), 1);
  EXPECT_EQ(*std::max_element(seen.begin(), seen.end()), 1);
}

TEST(PDgradedLattice, ZoneOffTheCoarseGridIsSnappedOutwardAndSaysSo)
{
  GradedLattice lattice(2, box(0, 4, 0, 2), 0.25, {zone(1, box(1.1, 1.9, 0.5, 1.4))});
  ASSERT_EQ(lattice.notes().size(), 1u);
  EXPECT_NE(lattice.notes()[0].find("snapped outward to the cells of level 0"), std::string::npos)
      << lattice.notes()[0];
  EXPECT_NE(lattice.notes()[0].find("x 1 2, y 0.5 1.5"), std::string::npos) << lattice.notes()[0];
  EXPECT_DOUBLE_EQ(lattice.zones()[0].box.lo[0], 1.0);
  EXPECT_DOUBLE_EQ(lattice.zones()[0].box.hi[1], 1.5);
  EXPECT_EQ(lattice.count(), 176);
  // a zone on the grid moves nowhere
  GradedLattice exact(2, box(0, 4, 0, 2), 0.25, {zone(1, box(1, 2, 0.5, 1.5))});
  EXPECT_TRUE(exact.notes().empty());
}

TEST(PDgradedLattice, BadZonesAreRejectedWithAMessage)
{
  const auto body = box(0, 4, 0, 2);
  const auto inner = zone(1, box(1, 2, 0.5, 1.5));
  struct Case {
    std::vector<GradedZone> zones;
    const char *text;
  };
  const std::vector<Case> cases = {
      {{zone(1, box(3, 5, 0, 1))}, "zone 1 (level 1) is not inside the body: x from 3 to 5"},
      {{zone(1, box(-1, -0.5, 0, 1))}, "is not inside the body"},
      {{zone(1, box(1, 2, 1, 1))}, "zone 1 (level 1) is empty along y (1 to 1)"},
      {{zone(1, box(2, 1, 0, 1))}, "is empty along x"},
      {{inner, zone(2, box(2.5, 3, 0.5, 1))},
       "zone 2 (level 2) is not inside the zones of level 1"},
      {{inner, zone(2, box(1.5, 2.5, 0.5, 1))}, "lies in it but in no zone of level 1"},
      {{zone(2, box(1, 2, 0.5, 1.5))}, "is not inside the zones of level 1"},
      {{inner, zone(3, box(1.25, 1.5, 0.75, 1))},
       "zone 2 (level 3) is not inside the zones of "
       "level 2"},
      {{zone(0, box(1, 2, 0.5, 1.5))}, "zone 1: level must be 1 to 20, got 0"},
  };
  for (const auto &c : cases) {
    const std::string msg = message_of(2, body, 0.25, c.zones);
    EXPECT_NE(msg.find(c.text), std::string::npos)
        << "expected '" << c.text << "', got '" << msg << "'";
  }
  EXPECT_NE(
      message_of(2, box(0, 4.1, 0, 2), 0.25, {})
          .find("the body's length along x (4.1) must be a whole number of coarsest spacings"),
      std::string::npos);
  EXPECT_NE(message_of(2, body, 0.0, {}).find("dx0 must be a finite number > 0, got 0"),
            std::string::npos);
  EXPECT_NE(message_of(2, box(0, 4, 1, 1), 0.25, {}).find("the body is empty along y"),
            std::string::npos);
  EXPECT_NE(message_of(4, body, 0.25, {}).find("dimension must be 2 or 3"), std::string::npos);
  // 3D: the z bounds of a zone count
  EXPECT_NE(message_of(3, box(0, 2, 0, 1, 0, 1), 0.25, {zone(1, box(0.5, 1, 0.25, 0.5, 0.5, 1.5))})
                .find("is not inside the body: z from 0.5 to 1.5"),
            std::string::npos);
}

// a zone of level 2 that shares an edge with its zone of level 1 puts level-2 nodes next
// to level-0 ones (a factor 4 within one horizon); one horizon of level 1 between them
// (3 cells of level 1 for m = 3) keeps every change of spacing to 2
TEST(PDgradedLattice, SharpTransitionsAreReported)
{
  pdfrac::GradedBox body;
  body.hi[0] = 0.032;
  body.hi[1] = 0.016;
  auto zone = [](int level, double xlo, double xhi) {
    pdfrac::GradedZone z;
    z.level = level;
    z.box.lo[0] = xlo;
    z.box.hi[0] = xhi;
    z.box.hi[1] = 0.016;
    return z;
  };
  const pdfrac::GradedLattice sharp(2, body, 0.002, {zone(1, 0.016, 0.032), zone(2, 0.016, 0.032)});
  const auto notes = sharp.sharp_transitions(3);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("zone 2 (level 2)"), std::string::npos) << notes[0];
  // level 1 from 0.010: 6 mm = 6 cells of level 1 beyond the level-2 zone
  const pdfrac::GradedLattice graded(2, body, 0.002, {zone(1, 0.010, 0.032), zone(2, 0.016, 0.032)});
  EXPECT_TRUE(graded.sharp_transitions(3).empty());
  // 2 mm of level 1 (2 cells) is less than one horizon (3 cells)
  const pdfrac::GradedLattice narrow(2, body, 0.002, {zone(1, 0.014, 0.032), zone(2, 0.016, 0.032)});
  EXPECT_EQ(narrow.sharp_transitions(3).size(), 1u);
}
