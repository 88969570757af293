/* contact candidates from the cell grid: exactly the pairs of a brute-force search, each
   once, on the owning side, for slow and fast nodes, owned nodes and ghosts, periodic
   images, 2D node sets and nodes spread far apart */

#include "core/contact_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using pdfrac::CandidatePair;
using pdfrac::ContactSearch;

namespace {
struct NodeSet {
  int nowned = 0;
  std::vector<double> x, slack;
  std::vector<long> key;
  int size() const { return (int) slack.size(); }
  void add(double px, double py, double pz, double s, long k)
  {
    x.insert(x.end(), {px, py, pz});
    slack.push_back(s);
    key.push_back(k);
  }
};

std::set<std::pair<int, int>> brute_force(const NodeSet &n, double base)
{
  std::set<std::pair<int, int>> out;
  for (int a = 0; a < n.nowned; a++)
    for (int b = 0; b < n.size(); b++) {
      if (n.key[a] >= n.key[b]) continue;
      double r2 = 0.0;
      for (int d = 0; d < 3; d++) r2 += std::pow(n.x[3 * a + d] - n.x[3 * b + d], 2);
      const double reach = base + n.slack[a] + n.slack[b];
      if (r2 < reach * reach) out.insert({a, b});
    }
  return out;
}

// the found pairs as a set; fails if one was found twice or is oriented wrongly
std::set<std::pair<int, int>> found(ContactSearch &search, const NodeSet &n, double base)
{
  std::vector<CandidatePair> pairs;
  search.find(n.nowned, n.size(), n.x.data(), n.slack.data(), n.key.data(), base, pairs);
  std::set<std::pair<int, int>> out;
  for (const auto &p : pairs) {
    EXPECT_LT(p.a, n.nowned) << "a pair is kept where its first node is owned";
    EXPECT_LT(n.key[p.a], n.key[p.b]) << "pairs are oriented by key";
    EXPECT_TRUE(out.insert({p.a, p.b}).second) << "pair " << p.a << " " << p.b << " twice";
  }
  return out;
}

// a jittered simple cubic lattice (spacing 1), some nodes owned, the rest ghosts with keys
// of their own; a share of the nodes fast with slacks up to smax
NodeSet lattice(int nx, int ny, int nz, double jitter, double smin, double smax, double fast_share,
                unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  NodeSet n;
  long k = 0;
  for (int iz = 0; iz < nz; iz++)
    for (int iy = 0; iy < ny; iy++)
      for (int ix = 0; ix < nx; ix++) {
        const double s = u01(gen) < fast_share ? smin + (smax - smin) * u01(gen) : smin;
        n.add(ix + jitter * u(gen), iy + jitter * u(gen), nz > 1 ? iz + jitter * u(gen) : 0.0, s,
              1000 + 7 * (k++ % 997) + k / 997);    // keys not in index order
      }
  n.nowned = (int) (0.6 * n.size());
  return n;
}
}    // namespace

TEST(ContactSearch, SlowNodesOnlyMatchBruteForce)
{
  const NodeSet n = lattice(9, 8, 7, 0.3, 0.04, 0.04, 0.0, 1);
  ContactSearch search;
  const auto ref = brute_force(n, 1.35);
  EXPECT_EQ(found(search, n, 1.35), ref);
  EXPECT_GT(ref.size(), 100u) << "the test needs candidates";
}

TEST(ContactSearch, FastNodesMatchBruteForce)
{
  for (double share : {0.02, 0.2, 1.0}) {
    const NodeSet n = lattice(10, 9, 8, 0.35, 0.02, 1.2, share, 2);
    ContactSearch search;
    const auto ref = brute_force(n, 1.35);
    EXPECT_EQ(found(search, n, 1.35), ref) << "fast share " << share;
  }
}

TEST(ContactSearch, PlanarNodeSet)
{
  const NodeSet n = lattice(25, 20, 1, 0.3, 0.05, 0.8, 0.1, 3);
  ContactSearch search;
  const auto ref = brute_force(n, 1.35);
  EXPECT_EQ(found(search, n, 1.35), ref);
  EXPECT_GT(ref.size(), 100u);
}

// periodic images are ghosts with their node's key: a node never pairs with its own image,
// and a pair across the boundary is kept once, where its smaller key is owned
TEST(ContactSearch, PeriodicImagesShareTheirNodesKey)
{
  NodeSet n = lattice(6, 6, 6, 0.2, 0.05, 0.05, 0.0, 4);
  n.nowned = n.size();
  const int nowned = n.nowned;
  for (int k = 0; k < nowned; k++)
    if (n.x[3 * k] < 2.0)
      n.add(n.x[3 * k] + 6.0, n.x[3 * k + 1], n.x[3 * k + 2], n.slack[k], n.key[k]);
  ContactSearch search;
  const auto ref = brute_force(n, 1.35);
  const auto got = found(search, n, 1.35);
  EXPECT_EQ(got, ref);
  int across = 0;
  for (const auto &p : got) across += p.second >= nowned;
  EXPECT_GT(across, 10) << "pairs across the periodic boundary must be found";
}

// nodes spread far apart get larger cells, not a huge grid, and the pairs are still exact
TEST(ContactSearch, FarApartNodesKeepTheGridSmall)
{
  NodeSet n = lattice(6, 6, 6, 0.3, 0.05, 0.6, 0.2, 5);
  for (int k = 0; k < 40; k++) {
    const double far = 1.0e4 * (k + 1);
    n.add(far, -far, 0.5 * far, 0.05, 50000 + 2 * k);
    n.add(far + 0.9, -far, 0.5 * far, 0.05, 50001 + 2 * k);    // a pair out there
  }
  n.nowned = n.size();
  ContactSearch search;
  const auto ref = brute_force(n, 1.35);
  EXPECT_EQ(found(search, n, 1.35), ref);
  // with cells of the far-flung extent each node checks every other
  EXPECT_LT(search.checks(), (long) n.size() * n.size());
}

TEST(ContactSearch, EmptyAndSingleNode)
{
  ContactSearch search;
  NodeSet n;
  EXPECT_TRUE(found(search, n, 1.0).empty());
  n.add(0, 0, 0, 0.1, 1);
  n.nowned = 1;
  EXPECT_TRUE(found(search, n, 1.0).empty());
  n.add(0.5, 0, 0, 0.1, 2);
  EXPECT_EQ(found(search, n, 1.0).size(), 1u);
}

// the grid is what makes it cheap: slow nodes of a lattice check a few dozen others each
TEST(ContactSearch, SlowLatticeChecksFewNodes)
{
  const NodeSet n = lattice(20, 20, 20, 0.0, 0.02, 0.02, 0.0, 6);
  ContactSearch search;
  std::vector<CandidatePair> pairs;
  search.find(n.nowned, n.size(), n.x.data(), n.slack.data(), n.key.data(), 1.35, pairs);
  EXPECT_LT((double) search.checks() / n.nowned, 80.0);
}

// refresh after some nodes moved: the old pairs of the others plus the new ones are exactly
// the pairs of the new positions (those of the last find for nodes that did not move)
TEST(ContactSearch, RefreshGivesThePairsOfTheNewPositions)
{
  for (double share : {0.0, 0.1}) {
    NodeSet n = lattice(9, 9, 8, 0.3, 0.03, 0.9, share, 7);
    ContactSearch search;
    std::vector<CandidatePair> pairs;
    search.find(n.nowned, n.size(), n.x.data(), n.slack.data(), n.key.data(), 1.35, pairs);
    std::mt19937 gen(8);
    std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
    for (int round = 0; round < 6; round++) {
      // a few nodes, owned and ghosts, some twice in a row, move and get new slacks
      std::vector<int> moved;
      for (int k = 0; k < n.size(); k++)
        if (u01(gen) < 0.03 || (round > 0 && k % 97 == 5)) moved.push_back(k);
      std::vector<char> is_moved(n.size(), 0);
      for (int k : moved) {
        is_moved[k] = 1;
        for (int d = 0; d < 3; d++) n.x[3 * k + d] += 0.8 * u(gen);
        n.slack[k] = u01(gen) < 0.5 ? 0.03 : 0.6 * u01(gen);
      }
      std::vector<CandidatePair> kept;
      for (const auto &p : pairs)
        if (!is_moved[p.a] && !is_moved[p.b]) kept.push_back(p);
      pairs = kept;
      search.refresh(moved, n.nowned, n.x.data(), n.slack.data(), n.key.data(), 1.35, pairs);
      std::set<std::pair<int, int>> got;
      for (const auto &p : pairs) {
        EXPECT_LT(p.a, n.nowned);
        EXPECT_LT(n.key[p.a], n.key[p.b]);
        EXPECT_TRUE(got.insert({p.a, p.b}).second) << "pair " << p.a << " " << p.b << " twice";
      }
      EXPECT_EQ(got, brute_force(n, 1.35)) << "share " << share << ", round " << round;
      // a refresh searches around the moved nodes only
      EXPECT_LT(search.checks(), 400L * (long) moved.size() + 1000L);
    }
  }
}

TEST(ContactSearch, CountBeyondSlack)
{
  const int n = 1003;    // not a multiple of any vector length
  std::vector<double> x(3 * n), xref(3 * n), slack(n);
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int expected = 0;
  for (int k = 0; k < n; k++) {
    slack[k] = 0.5 + 0.25 * u(gen);
    double d2 = 0.0;
    for (int c = 0; c < 3; c++) {
      xref[3 * k + c] = 10.0 * u(gen);
      const double dx = 0.45 * u(gen);
      x[3 * k + c] = xref[3 * k + c] + dx;
      d2 += (x[3 * k + c] - xref[3 * k + c]) * (x[3 * k + c] - xref[3 * k + c]);
    }
    expected += d2 > slack[k] * slack[k];
  }
  EXPECT_GT(expected, 10);
  EXPECT_LT(expected, n - 10);
  EXPECT_EQ(pdfrac::count_beyond_slack(n, x.data(), xref.data(), slack.data()), expected);
  EXPECT_EQ(pdfrac::count_beyond_slack(n, xref.data(), xref.data(), slack.data()), 0);

  // a list of nodes: every third one, counted against the same test one by one
  std::vector<int> listed;
  int expected_listed = 0;
  for (int k = 0; k < n; k += 3) {
    listed.push_back(k);
    expected_listed += pdfrac::count_beyond_slack(1, &x[3 * k], &xref[3 * k], &slack[k]);
  }
  EXPECT_GT(expected_listed, 3);
  EXPECT_LT(expected_listed, expected);
  EXPECT_EQ(pdfrac::count_beyond_slack_listed((int) listed.size(), listed.data(), x.data(),
                                              xref.data(), slack.data()),
            expected_listed);
  EXPECT_EQ(
      pdfrac::count_beyond_slack_listed(0, listed.data(), x.data(), xref.data(), slack.data()), 0);
}

// a node with a non-finite position (a run gone unstable, reported by the pair style) must
// not hang or break the search: the finite nodes keep their pairs
TEST(ContactSearch, NonFinitePositionNeitherHangsNorBreaksTheOthers)
{
  NodeSet n = lattice(5, 5, 5, 0.3, 0.05, 0.05, 0.0, 10);
  n.nowned = n.size();
  const auto ref = brute_force(n, 1.35);
  n.add(std::nan(""), 0.0, 0.0, 0.05, 99999);
  n.add(INFINITY, 1.0, 1.0, 0.05, 99998);
  n.nowned = n.size();
  ContactSearch search;
  EXPECT_EQ(found(search, n, 1.35), ref);
  std::vector<int> moved = {n.size() - 1, 0};
  std::vector<CandidatePair> pairs;
  search.refresh(moved, n.nowned, n.x.data(), n.slack.data(), n.key.data(), 1.35, pairs);
  for (const auto &p : pairs) EXPECT_TRUE(p.a < n.size() - 2 && p.b < n.size() - 2);
}
