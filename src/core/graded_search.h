/* PDFRAC: the candidate partners of the nodes of a graded node set, for the family build.
   One neighbour list at the largest horizon would give a fine node every node within the
   coarse horizon: (delta_coarse / dx_fine)^3 entries, 16,000 at a factor 4 and m = 4,
   where its family has 250. Here the nodes are sorted into classes of horizons within a
   factor 2, each class on its own grid of cells as wide as the reach within it, and a node
   looks into each class only as far as it can reach a node of that class: reach(i, j), the
   largest distance at which two nodes may interact (bond or family volume), must not
   decrease when the other node's horizon or spacing grows. */
#ifndef PDFRAC_CORE_GRADED_SEARCH_H
#define PDFRAC_CORE_GRADED_SEARCH_H

#include <functional>
#include <vector>

namespace pdfrac {

struct SearchNode {
  double x[3];
  double horizon, spacing;
};

// the partners of each query node in rows, ascending: row(i)[0 ... size(i)). The rows lie
// in blocks of about a million entries, not in one array: a growing array (1e8 candidates
// per rank on the seed's impact deck) needs up to three times its size while it doubles.
struct CandidateRows {
  std::vector<std::vector<int>> blocks;
  std::vector<int> block_end;    // one past the last query node of each block
  std::vector<const int *> first;
  std::vector<int> count;
  // each query node's smallest squared distance to a node within its reach, stored or not
  // (infinity if none)
  std::vector<double> nearest2;

  const int *row(int i) const { return first[i]; }
  int size(int i) const { return count[i]; }
  long total() const;
  void append(int i, const std::vector<int> &row);
};

// reach(horizon_i, spacing_i, horizon_j, spacing_j)
using SearchReach = std::function<double(double, double, double, double)>;
// keep(i, j, r2): whether row i stores partner j (a build that needs one end of each pair
// only stores half the rows)
using SearchKeep = std::function<bool(int, int, double)>;

// nodes [0, nquery) of nodes[0, n) are queried; every other node j (query node or not) with
// |x_j - x_i| <= reach(i, j) is a partner of i, stored if keep is empty or keeps it; dim 2:
// z is ignored
CandidateRows graded_candidates(int dim, int nquery, const std::vector<SearchNode> &nodes,
                                const SearchReach &reach, const SearchKeep &keep = nullptr);

}    // namespace pdfrac

#endif
