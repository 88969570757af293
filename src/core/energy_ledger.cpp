/* PDFRAC core: the energy ledger's running sums (see energy_ledger.h). */
#include "core/energy_ledger.h"

#include <cmath>

namespace pdfrac {

void EnergyLedger::reset()
{
  started_ = setup_open = first_run = have_end = false;
  w_ext = w_ext_abs = w_pen = w_move = w_move_abs = 0.0;
  pending_ext = pending_ext_abs = pending_pen = 0.0;
  target_start = projectile_start = projection_start = penalty_at_begin = shadow_start = 0.0;
  broken_start = body_start = 0.0;
  between = between_abs = target_end = shadow_end = 0.0;
}

void EnergyLedger::begin_run(const LedgerState &now)
{
  pending_ext = pending_ext_abs = pending_pen = 0.0;
  setup_open = true;
  penalty_at_begin = now.projectile_penalty;
  if (!started_) {
    started_ = true;
    first_run = true;
    target_start = now.target();
    projectile_start = now.projectile_kinetic + now.projectile_penalty;
    projection_start = now.projection;
    broken_start = now.broken;
    body_start = now.target() - now.broken;
    return;
  }
  if (have_end) {
    const double jump = now.target() - target_end;
    between += jump;
    between_abs += std::fabs(jump);
  }
}

void EnergyLedger::finish_setup(double ext_first, double ext_first_abs, double pen_first,
                                double shadow, double projectile_penalty)
{
  if (!setup_open) return;
  setup_open = false;
  pending_ext = ext_first;
  pending_ext_abs = ext_first_abs;
  pending_pen = pen_first;
  // the shadow term's reference: its value at the ledger's start, moved by any change between
  // runs (then booked whole as energy changed between runs)
  if (first_run)
    shadow_start = shadow;
  else if (have_end)
    shadow_start += shadow - shadow_end;
  if (first_run) projectile_start += projectile_penalty - penalty_at_begin;
  first_run = false;
}

void EnergyLedger::end_step(const StepWork &w)
{
  w_ext += pending_ext + w.ext_second;
  w_ext_abs += pending_ext_abs + w.ext_second_abs;
  w_pen += pending_pen + w.pen_second;
  w_move += w.move;
  w_move_abs += w.move_abs;
  pending_ext = w.ext_first;
  pending_ext_abs = w.ext_first_abs;
  pending_pen = w.pen_first;
}

void EnergyLedger::end_run(const LedgerState &now)
{
  target_end = now.target();
  shadow_end = now.shadow;
  have_end = true;
}

double EnergyLedger::residual(const LedgerState &now) const
{
  if (!started_) return 0.0;
  const double to_target = w_pen + (now.projection - projection_start);
  return (now.target() - target_start) - w_ext - w_move - between - to_target;
}

double EnergyLedger::energy_in() const
{
  if (!started_) return 0.0;
  return std::fabs(target_start) + w_ext_abs + w_move_abs + between_abs +
         std::fabs(projectile_start);
}

double EnergyLedger::relative_residual(const LedgerState &now) const
{
  const double scale = energy_in();
  return scale > 0.0 ? residual(now) / scale : 0.0;
}

double EnergyLedger::relative_excess(const LedgerState &now) const
{
  const double scale = energy_in();
  return scale > 0.0 ? (residual(now) - (now.broken - broken_start)) / scale : 0.0;
}

double EnergyLedger::relative_excess_bound(double kinetic, double projection) const
{
  // excess = (KE + elastic + contact) - body_start - all that was given, elastic + contact >= 0
  const double scale = energy_in();
  if (!started_ || !(scale > 0.0)) return 0.0;
  const double given = w_ext + w_move + between + w_pen + (projection - projection_start);
  return (kinetic - body_start - given) / scale;
}

void EnergyLedger::values(const LedgerState &now, double *out) const
{
  const double to_target = started_ ? w_pen + (now.projection - projection_start) : 0.0;
  out[LEDGER_KINETIC] = now.kinetic_group;
  out[LEDGER_ELASTIC] = now.elastic;
  out[LEDGER_CONTACT] = now.contact;
  out[LEDGER_BROKEN] = now.broken;
  out[LEDGER_TARGET] = now.target();
  out[LEDGER_EXTERNAL_WORK] = w_ext;
  out[LEDGER_PROJECTILE_KINETIC] = now.projectile_kinetic;
  out[LEDGER_PROJECTILE_PENALTY] = now.projectile_penalty;
  out[LEDGER_PROJECTILE_TO_TARGET] = to_target;
  out[LEDGER_PROJECTILE_DISSIPATION] =
      started_ ? projectile_start - (now.projectile_kinetic + now.projectile_penalty) - to_target
               : 0.0;
  out[LEDGER_RESIDUAL] = residual(now);
  out[LEDGER_ENERGY_IN] = energy_in();
  out[LEDGER_RELATIVE_RESIDUAL] = relative_residual(now);
  out[LEDGER_BETWEEN_RUNS] = between;
  out[LEDGER_SHADOW] = (started_ && !setup_open) ? now.shadow - shadow_start : 0.0;
  out[LEDGER_MOVE] = w_move;
}

bool InstabilityMonitor::check(double relative_excess)
{
  // (a negative excess, energy lost, is no sign of instability)
  const double r = relative_excess;
  if (!std::isfinite(r)) return true;
  const bool unstable = r > limit && r > previous;
  previous = r;
  return unstable;
}

}    // namespace pdfrac
