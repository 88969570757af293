/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: the energy ledger behind compute pd/energy/ledger (internal fix PD_LEDGER, group
   all, created by pair_style pd/bond and by the compute). Books the work of the forces other
   than the pair's and the projectiles' by the velocity-Verlet half-kick rule, and stops a run
   whose time step exceeds the stable bound once the ledger shows it has gone unstable.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(PD_LEDGER,FixPDLedger);
// clang-format on
#else

#ifndef LMP_FIX_PD_LEDGER_H
#define LMP_FIX_PD_LEDGER_H

#include "core/energy_ledger.h"
#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixPDLedger : public Fix {
 public:
  FixPDLedger(class LAMMPS *, int, char **);
  ~FixPDLedger() override;
  int setmask() override;
  void init() override;
  void setup_pre_reverse(int, int) override;
  void setup(int) override;
  void initial_integrate(int) override;
  void pre_reverse(int, int) override;
  void end_of_step() override;
  void post_run() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  // the state of the moved nodes at the last step's end, kept with their atoms
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;

  // the pair's force densities of this step (3 per local node), valid from post_force to the
  // next step's pair compute; nullptr while the ledger is idle
  const double *pair_forces()
  {
    if (!active) return nullptr;
    ensure_pair_forces();
    return fpair.data();
  }

  // the ledger's elements now (pdfrac::LEDGER_SIZE values, identical on every rank), with
  // element 1 the kinetic energy of the nodes of the group; collective
  void evaluate(double *values, int groupbit_kinetic);

  // the monitor's sampling: a pass over the nodes (kinetic energy) every kCheckEvery steps,
  // over all bonds (the balance) every kFullCheckEvery steps
  static constexpr int kCheckEvery = 10;
  static constexpr int kFullCheckEvery = 100;
  // relative residual above which a growing residual stops the run (see the doc page)
  static constexpr double kUnstableResidual = 0.1;

 private:
  bool active;     // this run: a compute asks, or the monitor is on
  bool monitor;    // the time step exceeds the stable bound
  int clients;     // computes pd/energy/ledger
  double ratio, dt_bound;
  // the half kicks the breaking bonds' forces missed (or got once too often), cumulative, as
  // part of the energy the broken bonds carried away
  double broken_kick;
  double broken_bond_kicks();
  bool warned;
  bool setup_open;    // the run's first half kick is still to be booked
  bool missed_run;    // a run went by unwatched after the ledger started
  int integrated;     // group bits of the nodes a velocity-Verlet fix integrates
  int moved;          // group bits of the nodes fix move moves (their motion is prescribed)
  int forced;         // group bits of the fixes that may add forces
  bigint run_start;

  bool ext_forces;               // a fix may add forces: f_pair is copied every step
  std::vector<double> fpair;     // the pair's force densities (local nodes, 3 each)
  bool fpair_valid;              // fpair is this step's
  int fpair_nlocal;              // nlocal when fpair was taken
  std::vector<double> vsetup;    // velocities at the setup (local, 3 each)
  // per moved node: unwrapped position, pair force (true force), kinetic energy at the last
  // step's end (allocated only while a fix move exists)
  static constexpr int kMovedValues = 7;
  double **moved_state;
  int moved_nmax;
  void store_moved_state();
  void moved_work(double &work, double &work_abs);

  pdfrac::EnergyLedger ledger;
  pdfrac::InstabilityMonitor unstable, unstable_fast;

  void snapshot_pair_forces();
  void ensure_pair_forces();
  pdfrac::LedgerState measure(int groupbit_kinetic);
  pdfrac::StepWork step_work(const double *const *v);
  double local_shadow();
  double shadow_sum();
  void check_stability(bool full);
};

}    // namespace LAMMPS_NS

#endif
#endif
