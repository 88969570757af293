/* PDFRAC: graded node sets (see graded_lattice.h). Zones are kept as integer cell ranges of
   the grid they refine, so "is this cell refined" is an exact integer test and the walk
   never compares rounded coordinates. */

#include "core/graded_lattice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace pdfrac {

namespace {
  const char kAxis[3] = {'x', 'y', 'z'};
  // a zone bound within this share of a cell of a grid line is on it (round-off in inputs)
  constexpr double kSnapTolerance = 1.0e-9;

  std::string num(double v)
  {
    char buf[32];
    snprintf(buf, sizeof(buf), "%.10g", v);
    return buf;
  }

  [[noreturn]] void fail(const std::string &what)
  {
    throw std::invalid_argument(what);
  }

  std::string zone_name(size_t n, int level)
  {
    return "zone " + std::to_string(n + 1) + " (level " + std::to_string(level) + ")";
  }

  // the 2^dim children of a cell, in the global order (z slowest)
  template <class F> void for_each_child(int dim, const long long cell[3], F f)
  {
    long long child[3] = {0, 0, 0};
    const int nz = dim == 3 ? 2 : 1;
    for (int cz = 0; cz < nz; cz++)
      for (int cy = 0; cy < 2; cy++)
        for (int cx = 0; cx < 2; cx++) {
          child[0] = 2 * cell[0] + cx;
          child[1] = 2 * cell[1] + cy;
          child[2] = dim == 3 ? 2 * cell[2] + cz : 0;
          f(child);
        }
  }

  std::string box_text(const GradedBox &b, int dim)
  {
    std::string s;
    for (int a = 0; a < dim; a++)
      s += std::string(a ? ", " : "") + kAxis[a] + " " + num(b.lo[a]) + " " + num(b.hi[a]);
    return s;
  }
}    // namespace

struct GradedLattice::Walk {
  double lo[3], hi[3];
  const std::function<void(const GradedNode &)> *emit;
  long long index;
};

GradedLattice::GradedLattice(int dim_, const GradedBox &body_, double dx0_,
                             const std::vector<GradedZone> &zones) :
    dim(dim_),
    nlevel(1), body(body_), dx0(dx0_), ncell{1, 1, 1}, side{1.0, 1.0, 1.0}, total(0)
{
  check_body();
  for (size_t n = 0; n < zones.size(); n++) {
    ranges.push_back(snap_zone(zones[n], n));
    if (zones[n].level + 1 > nlevel) nlevel = zones[n].level + 1;
  }
  for (size_t n = 0; n < ranges.size(); n++) check_nested(ranges[n], n);
  per_level.assign(nlevel, 0);
  long long cell[3] = {0, 0, 0};
  for (cell[2] = 0; cell[2] < ncell[2]; cell[2]++)
    for (cell[1] = 0; cell[1] < ncell[1]; cell[1]++)
      for (cell[0] = 0; cell[0] < ncell[0]; cell[0]++) total += leaves(0, cell, &per_level);
}

void GradedLattice::check_body()
{
  if (dim != 2 && dim != 3) fail("dimension must be 2 or 3, got " + std::to_string(dim));
  if (!(dx0 > 0.0) || !std::isfinite(dx0))
    fail("the coarsest spacing dx0 must be a finite number > 0, got " + num(dx0));
  for (int a = 0; a < dim; a++) {
    const double length = body.hi[a] - body.lo[a];
    if (!(length > 0.0) || !std::isfinite(length))
      fail(std::string("the body is empty along ") + kAxis[a] + " (" + num(body.lo[a]) + " to " +
           num(body.hi[a]) + ")");
    const double ratio = length / dx0;
    const double n = std::round(ratio);
    if (n < 1.0 || std::fabs(ratio - n) > 1.0e-8 * n || n > 1.0e12)
      fail(std::string("the body's length along ") + kAxis[a] + " (" + num(length) +
           ") must be a whole number of coarsest spacings dx0 = " + num(dx0) + ", got " +
           num(ratio) + " spacings");
    ncell[a] = (long long) n;
    // the cells tile the body exactly; side equals dx0 to round-off
    side[a] = length / n;
  }
}

double GradedLattice::spacing(int level) const
{
  return std::ldexp(dx0, -level);
}

double GradedLattice::body_volume() const
{
  double v = 1.0;
  for (int a = 0; a < dim; a++) v *= body.hi[a] - body.lo[a];
  return v;
}

// the zone as a range of cells of the grid of level - 1, grown outward to whole cells
GradedLattice::CellRange GradedLattice::snap_zone(const GradedZone &zone, size_t n)
{
  const int k = zone.level;
  if (k < 1 || k > kMaxLevel)
    fail("zone " + std::to_string(n + 1) + ": level must be 1 to " + std::to_string(kMaxLevel) +
         ", got " + std::to_string(k));
  const std::string name = zone_name(n, k);
  CellRange r;
  r.level = k;
  GradedZone used = zone;
  for (int a = 0; a < 3; a++) r.lo[a] = 0, r.hi[a] = 1;
  for (int a = 0; a < dim; a++) {
    const double zlo = zone.box.lo[a], zhi = zone.box.hi[a];
    if (!(zhi > zlo) || !std::isfinite(zlo) || !std::isfinite(zhi))
      fail(name + " is empty along " + kAxis[a] + " (" + num(zlo) + " to " + num(zhi) + ")");
    const double tol = kSnapTolerance * (body.hi[a] - body.lo[a]);
    if (zlo < body.lo[a] - tol || zhi > body.hi[a] + tol)
      fail(name + " is not inside the body: " + kAxis[a] + " from " + num(zlo) + " to " + num(zhi) +
           ", the body from " + num(body.lo[a]) + " to " + num(body.hi[a]));
    const double h = std::ldexp(side[a], -(k - 1));
    const long long nmax = ncell[a] << (k - 1);
    long long ilo = (long long) std::floor((zlo - body.lo[a]) / h + kSnapTolerance);
    long long ihi = (long long) std::ceil((zhi - body.lo[a]) / h - kSnapTolerance);
    ilo = std::max(0LL, std::min(ilo, nmax - 1));
    ihi = std::max(ilo + 1, std::min(ihi, nmax));
    r.lo[a] = ilo;
    r.hi[a] = ihi;
    used.box.lo[a] = body.lo[a] + ilo * h;
    used.box.hi[a] = body.lo[a] + ihi * h;
    if (ihi == nmax) used.box.hi[a] = body.hi[a];
  }
  bool moved = false;
  for (int a = 0; a < dim; a++) {
    const double tol = kSnapTolerance * (body.hi[a] - body.lo[a]);
    moved = moved || std::fabs(used.box.lo[a] - zone.box.lo[a]) > tol ||
            std::fabs(used.box.hi[a] - zone.box.hi[a]) > tol;
  }
  if (moved)
    snap_notes.push_back(name + " snapped outward to the cells of level " + std::to_string(k - 1) +
                         ": " + box_text(zone.box, dim) + " -> " + box_text(used.box, dim));
  snapped.push_back(used);
  return r;
}

// every cell of level k - 1 in a zone of level k must itself exist: its parent of level
// k - 2 lies in a zone of level k - 1
void GradedLattice::check_nested(const CellRange &r, size_t n) const
{
  if (r.level == 1) return;
  long long plo[3] = {0, 0, 0}, phi[3] = {1, 1, 1};
  for (int a = 0; a < dim; a++) {
    plo[a] = r.lo[a] / 2;
    phi[a] = (r.hi[a] + 1) / 2;
  }
  long long p[3];
  for (p[2] = plo[2]; p[2] < phi[2]; p[2]++)
    for (p[1] = plo[1]; p[1] < phi[1]; p[1]++)
      for (p[0] = plo[0]; p[0] < phi[0]; p[0]++) {
        if (refined(r.level - 2, p)) continue;
        std::string where;
        const double h = 1.0 / (1LL << (r.level - 2));
        for (int a = 0; a < dim; a++)
          where += std::string(a ? ", " : "") + num(body.lo[a] + (p[a] + 0.5) * h * side[a]);
        fail(zone_name(n, r.level) + " is not inside the zones of level " +
             std::to_string(r.level - 1) + ": the point (" + where +
             ") lies in it but in no zone of level " + std::to_string(r.level - 1) +
             " (a zone of level k must lie inside the zones of level k - 1)");
      }
}

std::vector<std::string> GradedLattice::sharp_transitions(int cells) const
{
  std::vector<std::string> out;
  for (size_t n = 0; n < ranges.size(); n++) {
    const CellRange &r = ranges[n];
    if (r.level < 2) continue;
    // the zone grown by `cells` cells of level k - 1 (clamped to the body): does any of
    // them lack its cell of level k - 1, i.e. is its parent of level k - 2 not refined?
    long long lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int a = 0; a < dim; a++) {
      lo[a] = std::max(0LL, r.lo[a] - cells);
      hi[a] = std::min(ncell[a] << (r.level - 1), r.hi[a] + cells);
    }
    bool sharp = false;
    long long c[3] = {0, 0, 0};
    for (c[2] = lo[2]; c[2] < hi[2] && !sharp; c[2]++)
      for (c[1] = lo[1]; c[1] < hi[1] && !sharp; c[1]++)
        for (c[0] = lo[0]; c[0] < hi[0] && !sharp; c[0]++) {
          bool inside = true;
          for (int a = 0; a < dim; a++) inside = inside && c[a] >= r.lo[a] && c[a] < r.hi[a];
          if (inside) continue;
          const long long parent[3] = {c[0] / 2, c[1] / 2, c[2] / 2};
          if (!refined(r.level - 2, parent)) sharp = true;
        }
    if (sharp)
      out.push_back(zone_name(n, r.level) + " comes within " + std::to_string(cells) +
                    " cells of level " + std::to_string(r.level - 1) + " of nodes of level " +
                    std::to_string(r.level - 2) +
                    ": the spacing changes by 4 or more within one horizon there");
  }
  return out;
}

bool GradedLattice::refined(int level, const long long cell[3]) const
{
  for (const auto &r : ranges) {
    if (r.level != level + 1) continue;
    bool inside = true;
    for (int a = 0; a < dim; a++) inside = inside && cell[a] >= r.lo[a] && cell[a] < r.hi[a];
    if (inside) return true;
  }
  return false;
}

long long GradedLattice::leaves(int level, const long long cell[3],
                                std::vector<long long> *by_level) const
{
  if (level + 1 >= nlevel || !refined(level, cell)) {
    if (by_level) (*by_level)[level]++;
    return 1;
  }
  long long count = 0;
  for_each_child(dim, cell,
                 [&](const long long *child) { count += leaves(level + 1, child, by_level); });
  return count;
}

void GradedLattice::walk_cell(Walk &w, int level, const long long cell[3]) const
{
  double lo[3] = {0.0, 0.0, 0.0}, h[3];
  for (int a = 0; a < dim; a++) {
    h[a] = std::ldexp(side[a], -level);
    lo[a] = body.lo[a] + cell[a] * h[a];
    // a cell wholly outside the sub-box: only its nodes' count matters
    if (lo[a] + h[a] < w.lo[a] || lo[a] > w.hi[a]) {
      w.index += leaves(level, cell, nullptr);
      return;
    }
  }
  if (level + 1 >= nlevel || !refined(level, cell)) {
    GradedNode node;
    node.x[2] = 0.0;
    node.volume = 1.0;
    bool inside = true;
    for (int a = 0; a < dim; a++) {
      node.x[a] = lo[a] + 0.5 * h[a];
      node.volume *= h[a];
      inside = inside && node.x[a] >= w.lo[a] && node.x[a] < w.hi[a];
    }
    node.dx = spacing(level);
    node.level = level;
    node.index = w.index++;
    if (inside) (*w.emit)(node);
    return;
  }
  for_each_child(dim, cell, [&](const long long *child) { walk_cell(w, level + 1, child); });
}

void GradedLattice::visit(const double lo[3], const double hi[3],
                          const std::function<void(const GradedNode &)> &emit) const
{
  Walk w;
  for (int a = 0; a < 3; a++) w.lo[a] = lo[a], w.hi[a] = hi[a];
  w.emit = &emit;
  w.index = 0;
  // the coarse cells in the global order: z slowest, x fastest; the walk stops after the
  // last row that can reach the sub-box
  const int slow = dim - 1;
  long long cell[3] = {0, 0, 0};
  for (cell[2] = 0; cell[2] < ncell[2]; cell[2]++)
    for (cell[1] = 0; cell[1] < ncell[1]; cell[1]++) {
      if (body.lo[slow] + cell[slow] * side[slow] > hi[slow]) return;
      for (cell[0] = 0; cell[0] < ncell[0]; cell[0]++) walk_cell(w, 0, cell);
    }
}

std::vector<GradedNode> GradedLattice::nodes() const
{
  const double inf = std::numeric_limits<double>::infinity();
  const double lo[3] = {-inf, -inf, -inf}, hi[3] = {inf, inf, inf};
  std::vector<GradedNode> out;
  out.reserve(total);
  visit(lo, hi, [&out](const GradedNode &n) { out.push_back(n); });
  return out;
}

}    // namespace pdfrac
