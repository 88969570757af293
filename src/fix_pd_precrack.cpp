/* ----------------------------------------------------------------------
   PDFRAC: fix pd/precrack
------------------------------------------------------------------------- */

#include "fix_pd_precrack.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "pdfrac_parse.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

FixPDPrecrack::FixPDPrecrack(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), reported(false)
{
  if (narg < 4)
    error->all(FLERR, "Illegal fix pd/precrack command: expected 'segment x1 y1 x2 y2' (2D) or "
                      "'rect ox oy oz ax ay az bx by bz' (3D), one or more times");

  // "1e400" is infinity to utils::numeric, and would cut every bond or none
  auto number = [&](const char *str, const std::string &what) {
    return pdfrac::finite_numeric(FLERR, str, lmp, "Fix pd/precrack", what);
  };
  const bool is2d = domain->dimension == 2;
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "segment") == 0) {
      if (!is2d) error->all(FLERR, "Fix pd/precrack: 'segment' is for 2D; use 'rect' in 3D");
      if (iarg + 5 > narg)
        error->all(FLERR, "Fix pd/precrack: 'segment' needs 4 values x1 y1 x2 y2");
      const std::string which = fmt::format("segment {} ", segments.size() + 1);
      pdfrac::CrackSegment s;
      s.a[0] = number(arg[iarg + 1], which + "x1");
      s.a[1] = number(arg[iarg + 2], which + "y1");
      s.b[0] = number(arg[iarg + 3], which + "x2");
      s.b[1] = number(arg[iarg + 4], which + "y2");
      if (s.a[0] == s.b[0] && s.a[1] == s.b[1])
        error->all(FLERR, "Fix pd/precrack: segment {} has zero length", segments.size() + 1);
      segments.push_back(s);
      iarg += 5;
    } else if (strcmp(arg[iarg], "rect") == 0) {
      if (is2d) error->all(FLERR, "Fix pd/precrack: 'rect' is for 3D; use 'segment' in 2D");
      if (iarg + 10 > narg)
        error->all(FLERR, "Fix pd/precrack: 'rect' needs 9 values: origin ox oy oz, edge vectors "
                          "ax ay az and bx by bz");
      const std::string which = fmt::format("rect {} ", rectangles.size() + 1);
      const char *names[9] = {"ox", "oy", "oz", "ax", "ay", "az", "bx", "by", "bz"};
      pdfrac::CrackRectangle r;
      for (int d = 0; d < 3; d++) {
        r.origin[d] = number(arg[iarg + 1 + d], which + names[d]);
        r.edge1[d] = number(arg[iarg + 4 + d], which + names[3 + d]);
        r.edge2[d] = number(arg[iarg + 7 + d], which + names[6 + d]);
      }
      const double *a = r.edge1, *b = r.edge2;
      const double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                           a[0] * b[1] - a[1] * b[0]};
      if (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] == 0.0)
        error->all(FLERR, "Fix pd/precrack: rect {} has parallel or zero edge vectors",
                   rectangles.size() + 1);
      rectangles.push_back(r);
      iarg += 10;
    } else
      error->all(FLERR, "Fix pd/precrack: unknown keyword '{}', expected 'segment' or 'rect'",
                 arg[iarg]);
  }
}

void FixPDPrecrack::init()
{
  if (!dynamic_cast<pdfrac::PDBondModel *>(force->pair))
    error->all(FLERR, "Fix pd/precrack requires a PDFRAC pair style (pd/bond)");
}

bool FixPDPrecrack::cuts(int imask, int jmask, const double *p, const double *q) const
{
  if (!((imask | jmask) & groupbit)) return false;
  for (const auto &s : segments)
    if (pdfrac::bond_crosses(s, p, q)) return true;
  for (const auto &r : rectangles)
    if (pdfrac::bond_crosses(r, p, q)) return true;
  return false;
}

bool FixPDPrecrack::cuts(int imask, int jmask, const double *p, const double *q,
                         bigint *count) const
{
  if (!((imask | jmask) & groupbit)) return false;
  bool any = false;
  int g = 0;
  for (const auto &s : segments) {
    if (pdfrac::bond_crosses(s, p, q)) {
      count[g]++;
      any = true;
    }
    g++;
  }
  for (const auto &r : rectangles) {
    if (pdfrac::bond_crosses(r, p, q)) {
      count[g]++;
      any = true;
    }
    g++;
  }
  return any;
}

std::string FixPDPrecrack::describe(int g) const
{
  if (g < (int) segments.size()) {
    const auto &s = segments[g];
    return fmt::format("segment {} ({} {} {} {})", g + 1, s.a[0], s.a[1], s.b[0], s.b[1]);
  }
  const int k = g - (int) segments.size();
  const auto &r = rectangles[k];
  return fmt::format("rect {} ({} {} {}  {} {} {}  {} {} {})", k + 1, r.origin[0], r.origin[1],
                     r.origin[2], r.edge1[0], r.edge1[1], r.edge1[2], r.edge2[0], r.edge2[1],
                     r.edge2[2]);
}

/* ----------------------------------------------------------------------
   a pre-crack that cuts nothing is almost always a mistake (coordinates in other units, or
   off the body), but the run is still valid: a WARNING, once, at the first setup that
   applied the fix. Whether any node's reference position lies within the largest bond
   length of the crack's bounding box tells "outside the body" from "between nodes".
------------------------------------------------------------------------- */

void FixPDPrecrack::report_idle_geometries(const std::vector<bigint> &cut_all, double reach,
                                           bool fresh)
{
  if (reported) return;
  reported = true;
  const int n = ngeometries();
  std::vector<int> near(n, 0), near_all(n, 0);
  const int dim = domain->dimension;
  double **x0 = atom->x0;
  for (int g = 0; g < n; g++) {
    if (cut_all[g] > 0) continue;
    double lo[3], hi[3];
    if (g < (int) segments.size()) {
      const auto &s = segments[g];
      for (int d = 0; d < 2; d++) {
        lo[d] = std::min(s.a[d], s.b[d]);
        hi[d] = std::max(s.a[d], s.b[d]);
      }
      lo[2] = hi[2] = 0.0;
    } else {
      const auto &r = rectangles[g - segments.size()];
      for (int d = 0; d < 3; d++) {
        const double c[4] = {r.origin[d], r.origin[d] + r.edge1[d], r.origin[d] + r.edge2[d],
                             r.origin[d] + r.edge1[d] + r.edge2[d]};
        lo[d] = std::min(std::min(c[0], c[1]), std::min(c[2], c[3]));
        hi[d] = std::max(std::max(c[0], c[1]), std::max(c[2], c[3]));
      }
    }
    for (int i = 0; i < atom->nlocal && !near[g]; i++) {
      bool inside = true;
      for (int d = 0; d < dim; d++)
        inside = inside && x0[i][d] >= lo[d] - reach && x0[i][d] <= hi[d] + reach;
      if (inside) near[g] = 1;
    }
  }
  if (n) MPI_Allreduce(near.data(), near_all.data(), n, MPI_INT, MPI_MAX, world);
  if (comm->me != 0) return;
  for (int g = 0; g < n; g++) {
    if (cut_all[g] > 0) continue;
    if (!near_all[g])
      error->warning(FLERR,
                     "Fix pd/precrack: {} of fix {} cuts no bond; it lies outside the body (no "
                     "node within {:.6g}, the largest bond length, of it): check its "
                     "coordinates (distance units of the box, not lattice units)",
                     describe(g), id, reach);
    else if (fresh)
      error->warning(FLERR,
                     "Fix pd/precrack: {} of fix {} cuts no bond; it lies between nodes or "
                     "along bonds (no bond crosses it strictly), or no node of group {} is next "
                     "to it",
                     describe(g), id, group->names[igroup]);
  }
}
