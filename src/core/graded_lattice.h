/* PDFRAC: graded node sets. A box body is cut into cells of a coarsest spacing dx0; a cell
   that lies inside a refinement zone of the next level is replaced by its 2^d children of
   half the spacing, recursively. Each node sits at the centre of its cell and owns the
   cell's volume, so the nodes tile the body: no gap, no overlap, volumes summing to the
   body's volume. The per-node spacing and level are what later parts (bond rule across
   resolutions, per-bond micromodulus, stable step, load balance) build on. */
#ifndef PDFRAC_CORE_GRADED_LATTICE_H
#define PDFRAC_CORE_GRADED_LATTICE_H

#include <functional>
#include <string>
#include <vector>

namespace pdfrac {

struct GradedBox {
  double lo[3] = {0.0, 0.0, 0.0};
  double hi[3] = {0.0, 0.0, 0.0};
};

// a refinement zone: cells of level - 1 inside it become cells of `level` (spacing
// dx0 / 2^level); level >= 1
struct GradedZone {
  int level = 1;
  GradedBox box;
};

struct GradedNode {
  double x[3];        // the cell's centre (z = 0 in 2D)
  double volume;      // the cell's volume (its area in 2D)
  double dx;          // the level's nominal spacing, dx0 / 2^level
  int level;          // 0 = coarsest
  long long index;    // place in the global order (0-based), the same for any sub-box
};

class GradedLattice {
 public:
  static constexpr int kMaxLevel = 20;

  // throws std::invalid_argument with a message naming the bad input: a body length that
  // is not a whole number of dx0, an empty zone, a zone outside the body, a zone of level
  // k not inside the cells of level k - 1
  GradedLattice(int dim, const GradedBox &body, double dx0, const std::vector<GradedZone> &zones);

  int dimension() const { return dim; }
  int max_level() const { return nlevel - 1; }
  double spacing(int level) const;
  // the zones as used: each snapped outward to the cell grid of the level above it
  const std::vector<GradedZone> &zones() const { return snapped; }
  // one line for each zone the snap moved (what it was and what it became)
  const std::vector<std::string> &notes() const { return snap_notes; }
  // one line for each zone of level k >= 2 that comes within `cells` cells of level k - 1
  // of cells of level k - 2: the spacing changes by 4 or more within that distance (with
  // cells = m, within one horizon of level k - 1)
  std::vector<std::string> sharp_transitions(int cells) const;
  long long count() const { return total; }
  long long count_at_level(int level) const { return per_level[level]; }
  double body_volume() const;
  // the cells of the coarsest grid along each axis
  long long cells(int axis) const { return ncell[axis]; }

  // every node whose centre lies in [lo, hi) on each of the dim axes, in the global order;
  // sub-boxes that tile the body see every node exactly once, with the same index
  void visit(const double lo[3], const double hi[3],
             const std::function<void(const GradedNode &)> &emit) const;
  std::vector<GradedNode> nodes() const;

 private:
  // a zone as a half-open range of cells of the grid of level - 1
  struct CellRange {
    int level;
    long long lo[3], hi[3];
  };
  struct Walk;

  int dim, nlevel;
  GradedBox body;
  double dx0;
  long long ncell[3];
  double side[3];    // coarsest cell side along each axis: body length / cells
  std::vector<GradedZone> snapped;
  std::vector<CellRange> ranges;
  std::vector<std::string> snap_notes;
  std::vector<long long> per_level;
  long long total;

  void check_body();
  CellRange snap_zone(const GradedZone &zone, size_t n);
  void check_nested(const CellRange &r, size_t n) const;
  bool refined(int level, const long long cell[3]) const;
  long long leaves(int level, const long long cell[3], std::vector<long long> *by_level) const;
  void walk_cell(Walk &w, int level, const long long cell[3]) const;
};

}    // namespace pdfrac

#endif
