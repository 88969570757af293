/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: compute pd/damage/atom, 1 - intact family volume / initial family volume,
   over all bonds or the matrix or fiber bonds of a lamina
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(pd/damage/atom,ComputePDDamageAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_PD_DAMAGE_ATOM_H
#define LMP_COMPUTE_PD_DAMAGE_ATOM_H

#include "compute.h"
#include "fix_pd_family.h"

namespace LAMMPS_NS {

class ComputePDDamageAtom : public Compute {
 public:
  ComputePDDamageAtom(class LAMMPS *, int, char **);
  ~ComputePDDamageAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double *damage;
  double *intact;    // intact family volume, summed over both ends of each bond
  class FixPDFamily *family;
  FixPDFamily::DamageCursor since;    // where the last sum left off
  int bond_kind;                      // -1: all bonds, else PDBondModel::BondKind
};

}    // namespace LAMMPS_NS

#endif
#endif
