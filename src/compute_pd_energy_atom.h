/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: compute pd/energy/atom, strain energy density W of every node
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(pd/energy/atom,ComputePDEnergyAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_PD_ENERGY_ATOM_H
#define LMP_COMPUTE_PD_ENERGY_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputePDEnergyAtom : public Compute {
 public:
  ComputePDEnergyAtom(class LAMMPS *, int, char **);
  ~ComputePDEnergyAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double *energy;
  class FixPDFamily *family;
  bool state_based = false;    // the pair style gives W_i (PDEnergyModel::node_energy_density)
};

}    // namespace LAMMPS_NS

#endif
#endif
