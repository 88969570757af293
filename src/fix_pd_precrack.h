/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: fix pd/precrack, bonds crossing segments (2D) or rectangles (3D) broken at setup
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(pd/precrack,FixPDPrecrack);
// clang-format on
#else

#ifndef LMP_FIX_PD_PRECRACK_H
#define LMP_FIX_PD_PRECRACK_H

#include "core/crack_geometry.h"
#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixPDPrecrack : public Fix {
 public:
  FixPDPrecrack(class LAMMPS *, int, char **);
  int setmask() override { return 0; }
  void init() override;

  // bond from node p (mask imask) to q (mask jmask), reference coordinates
  bool cuts(int imask, int jmask, const double *p, const double *q) const;
  // the same, adding 1 to count[g] for every segment or rect g it crosses (segments first,
  // in the order given)
  bool cuts(int imask, int jmask, const double *p, const double *q, bigint *count) const;
  int ngeometries() const { return (int) (segments.size() + rectangles.size()); }
  bool needs_report() const { return !reported; }

  // after the first setup that applied this fix: a WARNING for each segment or rect that cut
  // no bond (cut_all: the bonds each cut, summed over ranks); reach: the largest bond
  // length; fresh: the families were built at this setup (else bonds across it may have
  // broken before, e.g. in the run that wrote a restart file). Collective.
  void report_idle_geometries(const std::vector<bigint> &cut_all, double reach, bool fresh);

 private:
  std::vector<pdfrac::CrackSegment> segments;
  std::vector<pdfrac::CrackRectangle> rectangles;
  bool reported;    // report_idle_geometries has run
  std::string describe(int g) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
