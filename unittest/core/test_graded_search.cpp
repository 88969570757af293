/* candidate partners of graded node sets (core/graded_search.h): on 2D and 3D sets of three
   levels the rows are exactly the pairs a search of all pairs finds within the mean rule's
   reach, and a fine node next to a coarse zone holds far fewer candidates than a list at
   the largest horizon would give it */

#include "core/graded_lattice.h"
#include "core/graded_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr double kM = 3.0;

// the mean rule's longest bond (HHB) or the node's own horizon
double reach(double hi, double dxi, double hj, double dxj)
{
  return std::max(0.5 * (hi + hj) + 0.25 * (dxi + dxj), hi + 0.5 * dxj);
}

std::vector<pdfrac::SearchNode> search_nodes(int dim, const std::vector<pdfrac::GradedNode> &g)
{
  std::vector<pdfrac::SearchNode> out;
  for (const auto &n : g)
    out.push_back({{n.x[0], n.x[1], dim == 3 ? n.x[2] : 0.0}, kM * n.dx, n.dx});
  return out;
}

void expect_all_pairs(int dim, const std::vector<pdfrac::SearchNode> &nodes, int nquery)
{
  const pdfrac::CandidateRows rows = pdfrac::graded_candidates(dim, nquery, nodes, reach);
  ASSERT_EQ((int) rows.count.size(), nquery);
  long total = 0, most = 0;
  for (int i = 0; i < nquery; i++) {
    std::vector<int> expected;
    for (int j = 0; j < (int) nodes.size(); j++) {
      if (j == i) continue;
      double r2 = 0.0;
      for (int d = 0; d < dim; d++) r2 += std::pow(nodes[j].x[d] - nodes[i].x[d], 2);
      const double r =
          reach(nodes[i].horizon, nodes[i].spacing, nodes[j].horizon, nodes[j].spacing);
      if (r2 <= r * r) expected.push_back(j);
    }
    const std::vector<int> got(rows.row(i), rows.row(i) + rows.size(i));
    ASSERT_EQ(got, expected) << "node " << i;
    total += (long) got.size();
    most = std::max(most, (long) got.size());
  }
  EXPECT_GT(total, 0);
  EXPECT_EQ(total, rows.total());
  std::printf(
      "[ measured ] %dD graded search: %d nodes, %ld candidate pairs, at most %ld per node, "
      "equal to the search of all pairs\n",
      dim, (int) nodes.size(), total, most);
}

pdfrac::GradedBox box(double xlo, double xhi, double ylo, double yhi, double zlo = 0.0,
                      double zhi = 0.0)
{
  pdfrac::GradedBox b;
  b.lo[0] = xlo, b.hi[0] = xhi, b.lo[1] = ylo, b.hi[1] = yhi, b.lo[2] = zlo, b.hi[2] = zhi;
  return b;
}

pdfrac::GradedZone zone(int level, const pdfrac::GradedBox &b)
{
  pdfrac::GradedZone z;
  z.level = level;
  z.box = b;
  return z;
}

}    // namespace

TEST(GradedSearch, RowsAreThePairsWithinReachIn2D)
{
  const pdfrac::GradedLattice lattice(2, box(0, 32, 0, 16), 2.0,
                                      {zone(1, box(8, 24, 0, 16)), zone(2, box(12, 20, 4, 12))});
  const auto nodes = search_nodes(2, lattice.nodes());
  // the first two thirds are queried: the others stand for ghosts
  expect_all_pairs(2, nodes, (int) (2 * nodes.size() / 3));
}

TEST(GradedSearch, RowsAreThePairsWithinReachIn3DAndFineNodesHoldFew)
{
  const pdfrac::GradedLattice lattice(
      3, box(0, 16, 0, 16, 0, 8), 2.0,
      {zone(1, box(4, 12, 4, 12, 0, 8)), zone(2, box(6, 10, 6, 10, 2, 6))});
  const auto nodes = search_nodes(3, lattice.nodes());
  expect_all_pairs(3, nodes, (int) nodes.size());
  // a fine node (horizon 1.5) and a list at the largest horizon (6) plus its HHB share
  const pdfrac::CandidateRows rows = pdfrac::graded_candidates(3, (int) nodes.size(), nodes, reach);
  long fine_most = 0;
  for (int i = 0; i < (int) nodes.size(); i++)
    if (nodes[i].horizon < 2.0) fine_most = std::max(fine_most, (long) rows.size(i));
  const double list_ball = 4.0 / 3.0 * M_PI * std::pow(6.0 + 1.0, 3) / std::pow(0.5, 3);
  EXPECT_LT(fine_most, list_ball / 5.0);
  std::printf("[ measured ] a fine node holds at most %ld candidates; a list at the largest "
              "horizon would hold about %.0f\n",
              fine_most, list_ball);
}

// a build that keeps one end of each pair (here the node of the smaller horizon, else of the
// lower index) gets exactly the kept pairs of the full rows, and each node's nearest distance
// over all of its pairs
TEST(GradedSearch, KeptRowsHoldOneEndOfEachPairAndTheNearestOfAll)
{
  const pdfrac::GradedLattice lattice(
      3, box(0, 16, 0, 16, 0, 8), 2.0,
      {zone(1, box(4, 12, 4, 12, 0, 8)), zone(2, box(6, 10, 6, 10, 2, 6))});
  const auto nodes = search_nodes(3, lattice.nodes());
  const int n = (int) nodes.size();
  auto keep = [&](int i, int j, double) {
    if (nodes[i].horizon != nodes[j].horizon) return nodes[i].horizon < nodes[j].horizon;
    return i < j;
  };
  // (the mean rule's reach alone: the same from both ends)
  auto mean_reach = [](double hi, double dxi, double hj, double dxj) {
    return 0.5 * (hi + hj) + 0.25 * (dxi + dxj);
  };
  const pdfrac::CandidateRows full = pdfrac::graded_candidates(3, n, nodes, mean_reach);
  const pdfrac::CandidateRows kept = pdfrac::graded_candidates(3, n, nodes, mean_reach, keep);
  long longest_full = 0, longest_kept = 0;
  for (int i = 0; i < n; i++) {
    std::vector<int> expected;
    double nearest2 = INFINITY;
    for (int k = 0; k < full.size(i); k++) {
      const int j = full.row(i)[k];
      double r2 = 0.0;
      for (int d = 0; d < 3; d++) r2 += std::pow(nodes[j].x[d] - nodes[i].x[d], 2);
      nearest2 = std::min(nearest2, r2);
      if (keep(i, j, r2)) expected.push_back(j);
    }
    ASSERT_EQ(std::vector<int>(kept.row(i), kept.row(i) + kept.size(i)), expected) << i;
    ASSERT_EQ(kept.nearest2[i], nearest2) << i;
    ASSERT_EQ(full.nearest2[i], nearest2) << i;
    longest_full = std::max(longest_full, (long) full.size(i));
    longest_kept = std::max(longest_kept, (long) kept.size(i));
  }
  // every pair of query nodes once
  EXPECT_EQ(2 * kept.total(), full.total());
  // the coarse nodes bordering finer ones no longer hold the longest rows
  EXPECT_LE(2 * longest_kept, longest_full);
  std::printf("[ measured ] kept rows: %ld of %ld candidates, longest row %ld of %ld\n",
              kept.total(), full.total(), longest_kept, longest_full);
}
