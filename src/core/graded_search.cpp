/* PDFRAC: candidate partners of graded node sets (see the header) */
#include "core/graded_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdfrac {
namespace {

  // the nodes of one class, sorted by the cell of a grid over their bounding box
  struct ClassGrid {
    double lo[3] = {0.0, 0.0, 0.0}, cell = 1.0;
    int n[3] = {1, 1, 1};
    double horizon_max = 0.0, spacing_max = 0.0;
    std::vector<int> members;          // node indices
    std::vector<int> start, sorted;    // first sorted member of each cell, and the nodes

    int index(int d, double v) const
    {
      const int k = (int) std::floor((v - lo[d]) / cell);
      return std::max(0, std::min(n[d] - 1, k));
    }
    void build(int dim, const std::vector<SearchNode> &nodes, double width)
    {
      double hi[3] = {0.0, 0.0, 0.0};
      for (int d = 0; d < 3; d++) {
        lo[d] = 1e300;
        hi[d] = -1e300;
      }
      for (int i : members)
        for (int d = 0; d < dim; d++) {
          lo[d] = std::min(lo[d], nodes[i].x[d]);
          hi[d] = std::max(hi[d], nodes[i].x[d]);
        }
      // (a class spread thinly over a large box gets wider cells: at most 8 per member)
      cell = width > 0.0 ? width : 1.0;
      long cells = 1;
      const double most = 8.0 * (double) members.size() + 1000.0;
      for (;;) {
        double total = 1.0;
        for (int d = 0; d < dim; d++) total *= 1.0 + std::floor((hi[d] - lo[d]) / cell);
        if (total <= most) break;
        cell *= 1.5;
      }
      for (int d = 0; d < 3; d++) {
        n[d] = d < dim ? 1 + (int) std::floor((hi[d] - lo[d]) / cell) : 1;
        if (d >= dim) lo[d] = 0.0;
        cells *= n[d];
      }
      std::vector<int> count(cells + 1, 0);
      std::vector<long> key(members.size());
      for (size_t k = 0; k < members.size(); k++) {
        const SearchNode &p = nodes[members[k]];
        key[k] = index(0, p.x[0]) +
                 (long) n[0] * (index(1, p.x[1]) + (long) n[1] * (dim == 3 ? index(2, p.x[2]) : 0));
        count[key[k] + 1]++;
      }
      start.assign(cells + 1, 0);
      for (long c = 0; c < cells; c++) start[c + 1] = start[c] + count[c + 1];
      std::vector<int> fill(start.begin(), start.end() - 1);
      sorted.resize(members.size());
      for (size_t k = 0; k < members.size(); k++) sorted[fill[key[k]]++] = members[k];
    }
  };

  // classes by horizon: [h_min 2^k, h_min 2^(k+1))
  int class_of(double h, double hmin)
  {
    return std::max(0, (int) std::floor(std::log2(h / hmin) + 1.0e-9));
  }

}    // namespace

CandidateRows graded_candidates(int dim, int nquery, const std::vector<SearchNode> &nodes,
                                const SearchReach &reach, const SearchKeep &keep)
{
  CandidateRows out;
  out.first.assign(nquery, nullptr);
  out.count.assign(nquery, 0);
  out.nearest2.assign(nquery, std::numeric_limits<double>::infinity());
  if (nodes.empty()) return out;
  double hmin = nodes[0].horizon;
  for (const SearchNode &p : nodes) hmin = std::min(hmin, p.horizon);
  int nclass = 0;
  for (const SearchNode &p : nodes) nclass = std::max(nclass, class_of(p.horizon, hmin) + 1);
  std::vector<ClassGrid> grids(nclass);
  for (int i = 0; i < (int) nodes.size(); i++) {
    ClassGrid &g = grids[class_of(nodes[i].horizon, hmin)];
    g.members.push_back(i);
    g.horizon_max = std::max(g.horizon_max, nodes[i].horizon);
    g.spacing_max = std::max(g.spacing_max, nodes[i].spacing);
  }
  for (ClassGrid &g : grids)
    if (!g.members.empty())
      g.build(dim, nodes, reach(g.horizon_max, g.spacing_max, g.horizon_max, g.spacing_max));

  std::vector<int> row;
  for (int i = 0; i < nquery; i++) {
    const SearchNode &a = nodes[i];
    row.clear();
    for (const ClassGrid &g : grids) {
      if (g.members.empty()) continue;
      const double r = reach(a.horizon, a.spacing, g.horizon_max, g.spacing_max);
      int klo[3], khi[3];
      for (int d = 0; d < 3; d++) {
        klo[d] = d < dim ? g.index(d, a.x[d] - r) : 0;
        khi[d] = d < dim ? g.index(d, a.x[d] + r) : 0;
      }
      for (int kz = klo[2]; kz <= khi[2]; kz++)
        for (int ky = klo[1]; ky <= khi[1]; ky++) {
          const long base = (long) g.n[0] * (ky + (long) g.n[1] * kz);
          for (int k = g.start[base + klo[0]]; k < g.start[base + khi[0] + 1]; k++) {
            const int j = g.sorted[k];
            if (j == i) continue;
            const SearchNode &b = nodes[j];
            double r2 = 0.0;
            for (int d = 0; d < dim; d++) r2 += (b.x[d] - a.x[d]) * (b.x[d] - a.x[d]);
            const double rij = reach(a.horizon, a.spacing, b.horizon, b.spacing);
            if (!(r2 <= rij * rij)) continue;
            out.nearest2[i] = std::min(out.nearest2[i], r2);
            if (!keep || keep(i, j, r2)) row.push_back(j);
          }
        }
    }
    std::sort(row.begin(), row.end());
    out.append(i, row);
  }
  return out;
}

// a block never grows past the capacity it was given, so the rows' addresses stay valid
// (moving a block with the outer vector keeps its storage)
void CandidateRows::append(int i, const std::vector<int> &row)
{
  constexpr size_t kBlock = 1u << 20;
  if (blocks.empty() || blocks.back().size() + row.size() > blocks.back().capacity()) {
    blocks.emplace_back();
    blocks.back().reserve(std::max(kBlock, row.size()));
    block_end.push_back(i);
  }
  block_end.back() = i + 1;
  std::vector<int> &block = blocks.back();
  first[i] = block.data() + block.size();
  count[i] = (int) row.size();
  block.insert(block.end(), row.begin(), row.end());
}

long CandidateRows::total() const
{
  long n = 0;
  for (int c : count) n += c;
  return n;
}

}    // namespace pdfrac
