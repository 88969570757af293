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
  ASSERT_EQ((int) rows.start.size(), nquery + 1);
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
    const std::vector<int> got(rows.partners.begin() + rows.start[i],
                               rows.partners.begin() + rows.start[i + 1]);
    ASSERT_EQ(got, expected) << "node " << i;
    total += (long) got.size();
    most = std::max(most, (long) got.size());
  }
  EXPECT_GT(total, 0);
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
    if (nodes[i].horizon < 2.0) fine_most = std::max(fine_most, rows.start[i + 1] - rows.start[i]);
  const double list_ball = 4.0 / 3.0 * M_PI * std::pow(6.0 + 1.0, 3) / std::pow(0.5, 3);
  EXPECT_LT(fine_most, list_ball / 5.0);
  std::printf("[ measured ] a fine node holds at most %ld candidates; a list at the largest "
              "horizon would hold about %.0f\n",
              fine_most, list_ball);
}
