/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: compute pd/dilatation/atom, the dilatation theta of each node that a
   state-based pair style (pd/lps) used in its last force computation
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(pd/dilatation/atom,ComputePDDilatationAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_PD_DILATATION_ATOM_H
#define LMP_COMPUTE_PD_DILATATION_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputePDDilatationAtom : public Compute {
 public:
  ComputePDDilatationAtom(class LAMMPS *, int, char **);
  ~ComputePDDilatationAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double *dilatation;
};

}    // namespace LAMMPS_NS

#endif
#endif
