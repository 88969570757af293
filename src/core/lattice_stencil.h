/* PDFRAC: the lattice stencil, free of LAMMPS.
   The bonds between nodes of one simple cubic (or square) lattice of equal volumes, as a
   uniform node set or a graded set's finest zone has them, evaluated as offsets in a grid
   of the nodes' positions: the partner of the node in cell c along offset k is in cell
   c + o_k, so consecutive nodes of a grid row read and write consecutive memory, where the
   rows of core/bond_loop.h gather and scatter through each bond's partner index.
   The rows stay the record of the bonds: build() marks the bonds it takes over (the caller
   moves them to the second part of their rows, for the row loop to skip), run() returns
   the ones that broke (the caller removes them from their rows). A bond is taken only when
   both its nodes are lattice nodes, its length is that of its lattice offset, and its
   geometry entry is that of most bonds of its grid row and offset (or differs from it by
   round-off, 1e-12 relative): per row and offset one set of coefficients, read from the
   same table as the row loop's. Silling's critical
   stretch only (a bond over s0 carries no force from that step on). */
#ifndef PDFRAC_CORE_LATTICE_STENCIL_H
#define PDFRAC_CORE_LATTICE_STENCIL_H

#include "core/bond_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace pdfrac {

// what one step of the stencil adds besides the forces
struct StencilStep {
  std::int64_t nbreak = 0;
  double eng_broken = 0.0;                    // V_i V_j c w s^2 r0 / 2 of the bonds that broke
  std::vector<std::pair<int, int>> broken;    // (node, partner) of each bond that broke
  int nonfinite = -1;                         // a local node with a non-finite force (-1: none)
  // energy and virial of the intact bonds (run() with ev)
  double energy = 0.0, virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
};

class LatticeStencil {
 public:
  static constexpr std::uint16_t kNoEntry = 0xFFFF;
  // coefficients this close (relative) are the same (see same_coefficients)
  static constexpr double kSameCoefficient = 1.0e-12;

  // the lattice of the candidates (nodes of equal volume): spacing a = the shortest bond
  // between two of them in the local rows, cells from the reference positions xref (3 per
  // node, local and ghost; a ghost's as its image sits), which must lie on the lattice to
  // 1e-6 a. Rows: nbond[i] bonds of local node i, partner[i][b] local or ghost indices,
  // entry[i][b] the index of the bond's coefficients (coefs). mark(i, b) for every bond
  // taken, row after row (all of a row's marks, then the next row's; the build reads no row
  // again once it marked the next one, so the caller may reorder it then). Returns the
  // number of bonds taken.
  template <class Tag, class Mark>
  long build(int nlocal, int nall, const double *xref, const unsigned char *candidate,
             const int *nbond, const Tag *const *partner, const std::uint16_t *const *entry,
             const BondCoef *coefs, Mark mark);

  // the nodes' indices changed (sorting, migration, new ghosts) but not the bonds: the
  // grid's map of cells and nodes made anew; a row's node that is not local now, or whose
  // row keep(i) says is not split as it was, takes its bonds back to the rows. Returns the
  // number of intact stencil bonds whose partner's cell holds no node now (its node was
  // deleted or is beyond the ghosts: the caller finds out from the rows, and builds anew)
  template <class Keep>
  long refresh(int nlocal, int nall, const double *xref, const unsigned char *candidate, Keep keep);
  // bond (i, j) broke in a step of the rows alone: no longer the stencil's (false: it was not)
  bool forget(int i, int j);

  // one step: the stencil bonds' forces (force densities, volume V at both ends) added to
  // f (3 per node, local and ghost), the bonds over their critical stretch broken; ev: the
  // intact bonds' energy (V c w s^2 r0 / 2 each: the pair style's sum of W_i V_i) and virial
  // (xx, yy, zz, xy, xz, yz of the pair forces) added to step
  void run(const double *x, double *f, const BondCoef *coefs, double volume, StencilStep &step,
           bool ev = false);

  long bonds() const { return nbond_total; }
  // the row kernel: AVX-512 where the CPU has it (x86-64 builds with GCC), else the plain
  // C++ one that the compiler vectorises; plain = true takes the latter anyway (tests)
  void use_plain_kernel(bool on) { plain = on; }
  const char *kernel_name() const;
  double spacing() const { return a; }
  int offsets() const { return (int) off.size(); }
  long cells() const { return ncell; }
  double bytes() const;
  void clear();

 private:
  // rows are run in whole vectors (the cells past a row's end have no bonds)
  static constexpr int kRowPad = 8;
  struct Segment {
    long c0;         // grid cell of its first node
    int n;           // nodes (consecutive cells of one grid row)
    size_t state;    // its first state byte: state[state + k stride() + q]
    size_t coef;     // its first entry and count: base[coef + k], count[coef + k]
    int stride() const { return (n + kRowPad - 1) / kRowPad * kRowPad; }
  };
  double a = 0.0;
  double origin[3] = {0.0, 0.0, 0.0};    // the lattice point of cell (0, 0, 0)
  int R = 0;
  long gx = 0, gy = 0, gz = 0, ncell = 0;
  long lo[3] = {0, 0, 0};          // the grid's first cell, in lattice coordinates
  std::vector<int> node_of;        // per cell: node, -1 empty, -2 two nodes in one cell
  std::vector<long> node_cell;     // per node: its cell, -1 none
  std::vector<int> seg_of_cell;    // per cell: the segment of its (local) node, -1 none
  std::vector<std::pair<long, int>> occupied;    // (cell, node) of the lattice nodes in the grid
  std::vector<long> off;                         // grid offset of each stencil offset
  std::vector<int> offset_of;                    // per (2R+1)^3 lattice offset: its k or -1
  std::vector<Segment> segments;
  std::vector<unsigned char> state;    // 1: intact stencil bond; 2: broke in this step
  std::vector<std::uint16_t> base;     // per segment and offset: the coefficients' entry
  std::vector<int> count;              // and its intact bonds
  std::vector<double> X, Y, Z, FX, FY, FZ;
  std::vector<double> rowx, rowy, rowz, ir0, cv, s0k, r0k, evrow;
  std::vector<int> nbk;
  long nbond_total = 0;
  bool plain = false;

  long cell_of(const long *c) const
  {
    return (c[0] - lo[0]) + gx * ((c[1] - lo[1]) + gy * (c[2] - lo[2]));
  }
  int offset_index(const long *d) const
  {
    for (int e = 0; e < 3; e++)
      if (d[e] < -R || d[e] > R) return -1;
    const long w = 2 * R + 1;
    return offset_of[(d[0] + R) + w * ((d[1] + R) + w * (d[2] + R))];
  }
  // do two entries give a bond the same force and threshold: the same entry, or values
  // apart by round-off only (the surface correction's sums differ in their last bits
  // from node to node along a row)
  static bool same_coefficients(const BondCoef *coefs, std::uint16_t e1, std::uint16_t e2)
  {
    if (e1 == e2) return true;
    const BondCoef &p = coefs[e1], &q = coefs[e2];
    auto close = [](double u, double v) {
      return std::fabs(u - v) <= kSameCoefficient * std::max(std::fabs(u), std::fabs(v));
    };
    return p.nofail == q.nofail && p.kind == q.kind && close(p.r0, q.r0) && close(p.coef, q.coef) &&
           close(p.s0, q.s0) && close(p.vj, q.vj);
  }
  template <class Tag>
  static double shortest_bond(int nlocal, int nall, const unsigned char *candidate,
                              const int *nbond, const Tag *const *partner,
                              const std::uint16_t *const *entry, const BondCoef *coefs);
  // one step of a segment: its coefficients from the table, its kernel, its broken bonds
  void load_coefficients(const Segment &s, const BondCoef *coefs, double volume);
  void run_kernel(const Segment &s, bool ev, double *evsum);
  void collect_breaks(const Segment &s, const BondCoef *coefs, double volume, StencilStep &step);
  // the lattice cell of each node (false: not a lattice node)
  bool lattice_cells(int nlocal, int nall, const double *xref, const unsigned char *candidate,
                     std::vector<long> &cellxyz, std::vector<unsigned char> &on, bool new_origin);
  void make_grid(int nlocal, int nall, const std::vector<long> &cellxyz,
                 std::vector<unsigned char> &on);
  // the grid's map of cells and nodes, from the nodes' lattice cells
  void place_nodes(int nall, const std::vector<long> &cellxyz, std::vector<unsigned char> &on);
  // each segment's first state byte and entry (one per offset), the entries' votes
  // cleared: returns the number of state bytes
  size_t lay_out_segments();
  // the bonds of a row's node leave the stencil
  void drop_cell(const Segment &s, int q);
  // the intact bonds into the cells that held a node and hold none now
  long bonds_to_vacated(const std::vector<std::pair<long, int>> &was_occupied) const;
  void finish_build(int nlocal);
};

// the lattice spacing: the shortest bond between two candidates (0: none)
template <class Tag>
double LatticeStencil::shortest_bond(int nlocal, int nall, const unsigned char *candidate,
                                     const int *nbond, const Tag *const *partner,
                                     const std::uint16_t *const *entry, const BondCoef *coefs)
{
  double shortest = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!candidate[i]) continue;
    for (int b = 0; b < nbond[i]; b++) {
      const int j = (int) partner[i][b];
      if (j < 0 || j >= nall || !candidate[j]) continue;
      const double r = coefs[entry[i][b]].r0;
      if (r > 0.0 && (shortest == 0.0 || r < shortest)) shortest = r;
    }
  }
  return shortest;
}

template <class Tag, class Mark>
long LatticeStencil::build(int nlocal, int nall, const double *xref, const unsigned char *candidate,
                           const int *nbond, const Tag *const *partner,
                           const std::uint16_t *const *entry, const BondCoef *coefs, Mark mark)
{
  clear();
  a = shortest_bond(nlocal, nall, candidate, nbond, partner, entry, coefs);
  if (a == 0.0) return 0;
  std::vector<long> cellxyz;
  std::vector<unsigned char> on;
  if (!lattice_cells(nlocal, nall, xref, candidate, cellxyz, on, true)) return 0;
  // the stencil's reach: the longest lattice offset of a bond of the right length
  auto lattice_bond = [&](int i, int b, long *d) {
    const int j = (int) partner[i][b];
    if (j < 0 || j >= nall || !on[j]) return false;
    double len = 0.0;
    for (int e = 0; e < 3; e++) {
      d[e] = cellxyz[3 * (size_t) j + e] - cellxyz[3 * (size_t) i + e];
      len += (double) (d[e] * d[e]);
    }
    const double r0 = coefs[entry[i][b]].r0;
    return len > 0.0 && std::fabs(std::sqrt(len) * a - r0) <= 1.0e-6 * r0;
  };
  R = 0;
  for (int i = 0; i < nlocal; i++) {
    long d[3];
    for (int b = 0; on[i] && b < nbond[i]; b++)
      if (lattice_bond(i, b, d))
        for (int e = 0; e < 3; e++) R = std::max(R, (int) std::labs(d[e]));
  }
  if (R == 0) return 0;
  make_grid(nlocal, nall, cellxyz, on);
  if (segments.empty()) return 0;
  // visit(s, q, i, b, d) for each lattice bond b of the rows' nodes, segment by segment
  auto each_lattice_bond =
      [&](const std::function<void(const Segment &, int, int, int, const long *)> &visit) {
        for (const Segment &s : segments)
          for (int q = 0; q < s.n; q++) {
            const int i = node_of[s.c0 + q];
            long d[3];
            for (int b = 0; b < nbond[i]; b++)
              if (lattice_bond(i, b, d)) visit(s, q, i, b, d);
          }
      };
  // the offsets that occur, in their order of appearance
  const long w = 2 * R + 1;
  offset_of.assign((size_t) (w * w * w), -1);
  each_lattice_bond([&](const Segment &, int, int, int, const long *d) {
    int &k = offset_of[(d[0] + R) + w * ((d[1] + R) + w * (d[2] + R))];
    if (k >= 0) return;
    k = (int) off.size();
    off.push_back(d[0] + gx * (d[1] + gy * d[2]));
  });
  const size_t nstate = lay_out_segments();
  // each row and offset's entry: the one most of its bonds have (Boyer-Moore vote)
  each_lattice_bond([&](const Segment &s, int, int i, int b, const long *d) {
    const size_t at = s.coef + offset_index(d);
    const std::uint16_t e = entry[i][b];
    if (count[at] == 0) {
      base[at] = e;
      count[at] = 1;
    } else
      count[at] += same_coefficients(coefs, base[at], e) ? 1 : -1;
  });
  // the bonds with their row's entry are the stencil's
  std::fill(count.begin(), count.end(), 0);
  state.assign(nstate, 0);
  each_lattice_bond([&](const Segment &s, int q, int i, int b, const long *d) {
    const int k = offset_index(d);
    const size_t at = s.coef + k;
    unsigned char &st = state[s.state + (size_t) k * s.stride() + q];
    // (one bond per node and offset: a second one, a duplicate, stays in the rows)
    if (!same_coefficients(coefs, base[at], entry[i][b]) || st) return;
    st = 1;
    count[at]++;
    nbond_total++;
    mark(i, b);
  });
  finish_build(nlocal);
  return nbond_total;
}

template <class Keep>
long LatticeStencil::refresh(int nlocal, int nall, const double *xref,
                             const unsigned char *candidate, Keep keep)
{
  if (segments.empty()) return 0;
  std::vector<long> cellxyz;
  std::vector<unsigned char> on;
  lattice_cells(nlocal, nall, xref, candidate, cellxyz, on, false);
  const std::vector<std::pair<long, int>> was_occupied(std::move(occupied));
  place_nodes(nall, cellxyz, on);
  for (const Segment &s : segments)
    for (int q = 0; q < s.n; q++) {
      const int n = node_of[s.c0 + q];
      if (n < 0 || n >= nlocal || !keep(n)) drop_cell(s, q);
    }
  return bonds_to_vacated(was_occupied);
}

}    // namespace pdfrac

#endif
