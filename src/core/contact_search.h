/* PDFRAC: candidate pairs for node-node contact, from a grid of cells.
   A pair (a, b) is a candidate when |x_a - x_b| < base + slack_a + slack_b: the contact
   distance (at most base) plus how far each node may move before the candidates are found
   again. Most nodes have the smallest slack and find their partners in the 27 cells around
   them; a node with a larger slack (a fast fragment) looks further, so that only it pays for
   its wider margin. The nodes are sorted by cell first: each row of cells is one contiguous
   stretch of the sorted coordinates. */
#ifndef PDFRAC_CORE_CONTACT_SEARCH_H
#define PDFRAC_CORE_CONTACT_SEARCH_H

#include <vector>

namespace pdfrac {

struct CandidatePair {
  int a, b;    // node indices, key[a] < key[b]
};

class ContactSearch {
 public:
  // Nodes [0, nall) at x (3 coordinates each) with their slacks (>= 0) and keys (unique per
  // node; periodic images share their node's key); nodes [0, nowned) are owned. Appends to
  // pairs every candidate pair with key_a < key_b whose node a is owned, each once, so that
  // over all ranks every pair is found by exactly one. Pairs of equal keys are skipped.
  template <class Key>
  void find(int nowned, int nall, const double *x, const double *slack, const Key *key, double base,
            std::vector<CandidatePair> &pairs);

  // distance checks done by the last find (for tests and the log)
  long checks() const { return nchecks; }

 private:
  struct Grid {
    double lo[3], h;
    int n[3];
    std::vector<int> start;                   // first sorted node of each cell, and the end
    std::vector<int> node;                    // sorted position -> node
    std::vector<double> xs, ys, zs, slack;    // sorted coordinates and slacks
    void build(const std::vector<int> &members, const double *x, const double *slack_of,
               double h_min);
    int cell_of(const double *p, int d) const;
  };
  Grid slow_grid, fast_grid;
  std::vector<int> slow, fast, hits;
  long nchecks = 0;
};

}    // namespace pdfrac

#endif
