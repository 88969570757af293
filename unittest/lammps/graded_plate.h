/* A 2D plate of pd/graded nodes for the command's tests: 100 x 40 mm, coarse cells of
   2.5 mm, refined twice around x = 10 mm, 2 mm thick; and the per-node values of a node
   set through compute property/atom. */
#ifndef PDFRAC_TEST_GRADED_PLATE_H
#define PDFRAC_TEST_GRADED_PLATE_H

#include "fix_pd_family.h"
#include "lammps.h"
#include "lmp_fixture.h"
#include "modify.h"

#include <map>
#include <string>

namespace pdtest {

const char *const kGradedPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
region box block -0.05 0.05 -0.02 0.02 -0.001 0.001 units box
create_box 1 box
pd/graded 1 0.0025 m 4 density 2440 thickness 0.002 region box zone 1 -0.01 0.03 -0.005 0.005 zone 2 0.0 0.02 -0.0025 0.0025
)";
const double kGradedPlateVolume = 0.1 * 0.04 * 0.002;
// 40 x 16 coarse cells; 16 x 4 become 4 cells of level 1 each, and 16 x 4 of those 4 cells
// of level 2 each
const long kGradedPlateNodes = 640 + 64 * 3 + 64 * 3;

// a per-atom value by atom ID (gathered on every rank), e.g. "vfrac" or "d_pd_dx"
inline std::map<long, double> property(LAMMPS_NS::LAMMPS *lmp, const std::string &name)
{
  const std::string id = "p_" + name;
  run(lmp, "compute " + id + " all property/atom " + name);
  auto values = per_atom_compute(lmp, id);
  run(lmp, "uncompute " + id);
  return values;
}

// the smallest and largest bond factor of the last patch-test correction (1, 1: none ran)
inline void patch_factors(LAMMPS_NS::LAMMPS *lmp, double &lo, double &hi)
{
  lo = hi = 1.0;
  LAMMPS_NS::FixPDFamily *family = LAMMPS_NS::FixPDFamily::find(lmp->modify);
  if (family && family->patch_summary.size() >= 2) {
    lo = family->patch_summary[0];
    hi = family->patch_summary[1];
  }
}

}    // namespace pdtest

#endif
