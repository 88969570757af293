/* PDFRAC: the force law of a stored bond, for styles that evaluate bonds outside the
   pair's loop (energy per node, J-integral): force density on node i from its partner j
   f_i = coefficient * s * e_ij (s = (r - r0)/r0), energy c w s^2 r0 / 2 per V_i V_j. */
#ifndef PDFRAC_PD_BOND_FORCE_H
#define PDFRAC_PD_BOND_FORCE_H

#include "fix_pd_family.h"
#include "pd_bond_model.h"

namespace pdfrac {

// c w of bond b of node i with partner j: the micromodulus of its kind (matrix or fiber)
// times its weight
inline double bond_coefficient(const PDBondModel &model, const LAMMPS_NS::FixPDFamily &family,
                               const int *type, int i, int j, int b)
{
  return model.bond_stiffness(type[i], type[j], family.kind(i, b)) * family.weight(i, b);
}

}    // namespace pdfrac

#endif
