/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: compute pd/bonds/atom, the intact bonds of each node: those its row stores (what
   the bond loop visits for it each step, its cost, a weight for balance and fix balance) or
   those of its family (stored on either end)
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(pd/bonds/atom,ComputePDBondsAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_PD_BONDS_ATOM_H
#define LMP_COMPUTE_PD_BONDS_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputePDBondsAtom : public Compute {
 public:
  ComputePDBondsAtom(class LAMMPS *, int, char **);
  ~ComputePDBondsAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double *count;
  bool family_count;    // count family: bonds stored on either end, else the row's own
  class FixPDFamily *family;
  void count_family();
};

}    // namespace LAMMPS_NS

#endif
#endif
