/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: compute pd/energy/ledger, the energy balance of a peridynamic run in energy units
   (target, external work, projectiles, residual); see doc/compute_pd_energy_ledger.rst
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(pd/energy/ledger,ComputePDEnergyLedger);
// clang-format on
#else

#ifndef LMP_COMPUTE_PD_ENERGY_LEDGER_H
#define LMP_COMPUTE_PD_ENERGY_LEDGER_H

#include "compute.h"
#include "core/energy_ledger.h"

namespace LAMMPS_NS {

class ComputePDEnergyLedger : public Compute {
 public:
  ComputePDEnergyLedger(class LAMMPS *, int, char **);
  void init() override;
  void compute_vector() override;

 private:
  double values[pdfrac::LEDGER_SIZE];
  class FixPDLedger *ledger;
};

}    // namespace LAMMPS_NS

#endif
#endif
