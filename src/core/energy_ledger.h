/* PDFRAC core: the energy ledger of a velocity-Verlet run (compute pd/energy/ledger), without
   LAMMPS. The caller measures the state (kinetic, elastic, contact, broken-bond and projectile
   energies) and sums the half-kick work of the forces over its nodes; this class keeps the
   running sums and forms the balance, its residual and the scale it is measured against.

   Half-kick rule. A half kick changes a node's velocity by dv = dt/2 F_total/m, and its kinetic
   energy by exactly dt/2 F_total . (v_start + v_end)/2; a part F of the force is booked the
   same share, dt/2 F . (v_start + v_end)/2. At the end of a step (velocity v, after the second
   half kick, whose start was v - dv) the second half kick gave dt/4 F . (2v - dv), and the
   first half kick of the next step, from v to v + dv with the same force, will give
   dt/4 F . (2v + dv): booked at the next step's end, so that the ledger at any step's end is
   that of the state then.

   Residual for linear forces. With pair forces linear in the positions (energy quadratic)
   and any other forces booked by this rule, the residual after n steps is exactly
   S_n - S_0 with the shadow term S = dt^2/8 sum_i F_pair,i . F_total,i / m_i (velocity
   Verlet's modified energy; derivation in doc/compute_pd_energy_ledger.rst): O(dt^2),
   bounded while the run is stable, growing with the motion when it is not. */
#ifndef PDFRAC_CORE_ENERGY_LEDGER_H
#define PDFRAC_CORE_ENERGY_LEDGER_H

namespace pdfrac {

// work of a force F over the two half kicks around a step's end: the step's second half kick
// (second) and the next step's first one (first); v: velocity at the step's end, dv: the
// velocity change of one half kick (dt/2 F_total/m)
struct KickWork {
  double second, first;
};
inline KickWork kick_work(double dt, const double F[3], const double v[3], const double dv[3])
{
  const double fv = F[0] * v[0] + F[1] * v[1] + F[2] * v[2];
  const double fdv = F[0] * dv[0] + F[1] * dv[1] + F[2] * dv[2];
  return {0.25 * dt * (2.0 * fv - fdv), 0.25 * dt * (2.0 * fv + fdv)};
}

// one node's share of the shadow term, dt^2/8 F_pair . F_total / m (accel = F_total/m)
inline double shadow_term(double dt, const double fpair[3], const double accel[3])
{
  return 0.125 * dt * dt * (fpair[0] * accel[0] + fpair[1] * accel[1] + fpair[2] * accel[2]);
}

// half-kick work summed over the nodes (and ranks) for one step's end: the external forces'
// work (and the sum of its per-node magnitudes, for the scale) and the projectiles' penalty
// forces' work, for the second half kick of the step and the first of the next
struct StepWork {
  double ext_second = 0.0, ext_second_abs = 0.0, pen_second = 0.0;
  double ext_first = 0.0, ext_first_abs = 0.0, pen_first = 0.0;
  // the energy a prescribed motion (fix move) gave its nodes this step (and its per-node
  // magnitudes): their kinetic energy change minus the work of the pair forces on them,
  // dKE - (F_pair,n + F_pair,n+1)/2 . (x_n+1 - x_n), the trapezoid that matches the change
  // of the bonds' energy
  double move = 0.0, move_abs = 0.0;
};

// the state measured now, in energy units, summed over all nodes and ranks
struct LedgerState {
  double kinetic = 0.0;               // of all nodes (the balance's)
  double kinetic_group = 0.0;         // of the compute's group (element 1)
  double elastic = 0.0;               // intact bonds
  double contact = 0.0;               // contact pairs of the pair style
  double broken = 0.0;                // energy the bonds held when they broke, cumulative
  double projectile_kinetic = 0.0;    // all projectiles
  double projectile_penalty = 0.0;
  double projection = 0.0;    // energy the projection contact gave the target, cumulative
  double shadow = 0.0;        // dt^2/8 sum F_pair . F_total / m over the integrated nodes
  double target() const { return kinetic + elastic + contact + broken; }
};

// the elements of the ledger (0-based; compute pd/energy/ledger's vector is 1-based)
enum LedgerElement {
  LEDGER_KINETIC = 0,
  LEDGER_ELASTIC,
  LEDGER_CONTACT,
  LEDGER_BROKEN,
  LEDGER_TARGET,
  LEDGER_EXTERNAL_WORK,
  LEDGER_PROJECTILE_KINETIC,
  LEDGER_PROJECTILE_PENALTY,
  LEDGER_PROJECTILE_TO_TARGET,
  LEDGER_PROJECTILE_DISSIPATION,
  LEDGER_RESIDUAL,
  LEDGER_ENERGY_IN,
  LEDGER_RELATIVE_RESIDUAL,
  LEDGER_BETWEEN_RUNS,
  LEDGER_SHADOW,
  LEDGER_MOVE,
  LEDGER_SIZE
};

class EnergyLedger {
 public:
  EnergyLedger() { reset(); }
  // forget everything: the next begin_run starts the ledger
  void reset();
  bool started() const { return started_; }

  // a run's start, the state now. The first run starts the ledger; at a later one the change
  // of the target energy since the end of the previous run (commands between runs: velocity,
  // set, displace_atoms, minimize) is booked as energy changed between runs. The pending first
  // half kick is dropped: the run's setup computes it again (finish_setup)
  void begin_run(const LedgerState &now);
  // once the setup's forces are complete: the first half kick of the run's first step, the
  // shadow term and the penalty energy then (the penalty shell may be set up after begin_run)
  void finish_setup(double ext_first, double ext_first_abs, double pen_first, double shadow,
                    double projectile_penalty);
  // a step's end
  void end_step(const StepWork &w);
  // a run's end: the target energy then, for the next begin_run
  void end_run(const LedgerState &now);

  // the ledger's elements now (LEDGER_SIZE values)
  void values(const LedgerState &now, double *out) const;
  double residual(const LedgerState &now) const;
  double energy_in() const;
  double relative_residual(const LedgerState &now) const;
  // the residual beyond the energy of the bonds broken since the start, relative to the energy
  // put in: what the intact body (kinetic, elastic, contact) holds beyond what it was given.
  // A bond that breaks leaves an O(dt) share of its last step's energy change unbooked (it
  // stops acting between two half kicks), at most its own energy: this measure is free of
  // it, and grows only when the integration makes energy
  double relative_excess(const LedgerState &now) const;
  // a lower bound of relative_excess from the kinetic energy of all nodes alone (the elastic
  // and contact energies are never negative): a pass over the nodes instead of the bonds
  // (projection: LedgerState::projection now)
  double relative_excess_bound(double kinetic, double projection) const;

  double external_work() const { return w_ext; }
  double move_work() const { return w_move; }
  double penalty_work() const { return w_pen; }
  double between_runs() const { return between; }

 private:
  bool started_;
  bool setup_open;                   // between begin_run and finish_setup
  bool first_run;                    // the ledger's first run, until finish_setup
  double w_ext, w_ext_abs, w_pen;    // booked
  double w_move, w_move_abs;
  double pending_ext, pending_ext_abs, pending_pen;           // next step's first half kick
  double target_start, projectile_start, projection_start;    // at the ledger's start
  double broken_start, body_start;    // broken bonds' energy, and the rest, at the start
  double penalty_at_begin;
  double shadow_start;
  double between, between_abs;
  double target_end, shadow_end;    // at the end of the last run
  bool have_end;
};

// Stops an unstable run: every check gets the relative excess (EnergyLedger::relative_excess);
// the run has gone unstable when it exceeds the threshold and has grown since the previous
// check (or is not finite)
class InstabilityMonitor {
 public:
  explicit InstabilityMonitor(double threshold = 0.1) : limit(threshold) { reset(); }
  void reset() { previous = 0.0; }
  bool check(double relative_excess);
  double threshold() const { return limit; }

 private:
  double limit, previous;
};

}    // namespace pdfrac

#endif
