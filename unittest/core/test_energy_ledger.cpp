/* the energy ledger's bookkeeping (core/energy_ledger.h) on masses and springs integrated by
   velocity Verlet in LAMMPS's order (half kick, drift, forces, half kick, end of step):
   the half-kick rule is the kinetic energy change exactly; a free mass under a constant force
   closes to round-off; with springs the residual is the shadow term's change to round-off,
   O(dt^2), for constant and time-varying external forces; beyond the stable bound it grows by
   orders of magnitude and the monitor stops the run, below it the monitor stays quiet */

#include "core/energy_ledger.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

using pdfrac::EnergyLedger;
using pdfrac::InstabilityMonitor;
using pdfrac::KickWork;
using pdfrac::LedgerState;
using pdfrac::StepWork;

namespace {

// masses on a line (x components only), each tied to the ground by a spring kg and to the
// next one by a spring kc; an external force fext(i, t) on each
struct Chain {
  std::vector<double> m, x, v, fpair, f;
  double kg, kc, dt, t;
  std::function<double(int, double)> fext;
  EnergyLedger ledger;

  Chain(int n, double kground, double kcouple, double step, std::function<double(int, double)> ext) :
      m(n), x(n, 0.0), v(n, 0.0), fpair(n), f(n), kg(kground), kc(kcouple), dt(step), t(0.0),
      fext(std::move(ext))
  {
    for (int i = 0; i < n; i++) m[i] = 1.0 + 0.3 * i;
  }
  int n() const { return (int) m.size(); }

  void forces()
  {
    for (int i = 0; i < n(); i++) fpair[i] = -kg * x[i];
    for (int i = 0; i + 1 < n(); i++) {
      const double s = kc * (x[i + 1] - x[i]);
      fpair[i] += s;
      fpair[i + 1] -= s;
    }
    for (int i = 0; i < n(); i++) f[i] = fpair[i] + fext(i, t);
  }

  LedgerState state() const
  {
    LedgerState s;
    for (int i = 0; i < n(); i++) {
      s.kinetic += 0.5 * m[i] * v[i] * v[i];
      s.elastic += 0.5 * kg * x[i] * x[i];
      s.shadow += 0.125 * dt * dt * fpair[i] * f[i] / m[i];
    }
    for (int i = 0; i + 1 < n(); i++) s.elastic += 0.5 * kc * (x[i + 1] - x[i]) * (x[i + 1] - x[i]);
    s.kinetic_group = s.kinetic;
    return s;
  }

  // the half-kick work of the external forces around the step's end
  StepWork work() const
  {
    StepWork w;
    for (int i = 0; i < n(); i++) {
      const double F[3] = {f[i] - fpair[i], 0.0, 0.0}, vi[3] = {v[i], 0.0, 0.0},
                   dv[3] = {0.5 * dt * f[i] / m[i], 0.0, 0.0};
      const KickWork k = pdfrac::kick_work(dt, F, vi, dv);
      w.ext_second += k.second;
      w.ext_second_abs += std::fabs(k.second);
      w.ext_first += k.first;
      w.ext_first_abs += std::fabs(k.first);
    }
    return w;
  }

  void setup()
  {
    forces();
    ledger.begin_run(state());
    const StepWork w = work();
    ledger.finish_setup(w.ext_first, w.ext_first_abs, 0.0, state().shadow, 0.0);
  }

  void step()
  {
    for (int i = 0; i < n(); i++) {
      v[i] += 0.5 * dt * f[i] / m[i];
      x[i] += dt * v[i];
    }
    t += dt;
    forces();
    for (int i = 0; i < n(); i++) v[i] += 0.5 * dt * f[i] / m[i];
    ledger.end_step(work());
  }

  double residual() const { return ledger.residual(state()); }
  double shadow_change() const
  {
    double out[pdfrac::LEDGER_SIZE];
    ledger.values(state(), out);
    return out[pdfrac::LEDGER_SHADOW];
  }
};

double constant_force(int i, double)
{
  return 0.7 - 0.4 * i;
}

}    // namespace

TEST(EnergyLedger, HalfKickWorkIsTheKineticEnergyChangeOfTheKick)
{
  const double m = 2.5, dt = 0.01, F[3] = {3.0, -1.5, 0.25}, v[3] = {0.4, 0.9, -2.0};
  double dv[3];
  for (int k = 0; k < 3; k++) dv[k] = 0.5 * dt * F[k] / m;
  const KickWork w = pdfrac::kick_work(dt, F, v, dv);
  double ke_end = 0.0, ke_before = 0.0, ke_after = 0.0;
  for (int k = 0; k < 3; k++) {
    ke_end += 0.5 * m * v[k] * v[k];
    ke_before += 0.5 * m * (v[k] - dv[k]) * (v[k] - dv[k]);
    ke_after += 0.5 * m * (v[k] + dv[k]) * (v[k] + dv[k]);
  }
  EXPECT_NEAR(w.second, ke_end - ke_before, 1e-15 * ke_end);
  EXPECT_NEAR(w.first, ke_after - ke_end, 1e-15 * ke_end);
  // both half kicks together: dt F.v
  EXPECT_NEAR(w.second + w.first, dt * (F[0] * v[0] + F[1] * v[1] + F[2] * v[2]), 1e-16);
}

TEST(EnergyLedger, FreeMassesUnderConstantForcesCloseToRoundOff)
{
  Chain c(3, 0.0, 0.0, 0.01, constant_force);
  c.v = {0.3, -0.2, 0.0};
  c.setup();
  const std::vector<double> x0 = c.x;
  for (int s = 0; s < 1000; s++) c.step();
  // W = F . displacement exactly for a constant force (no acceleration change)
  double w = 0.0;
  for (int i = 0; i < c.n(); i++) w += constant_force(i, 0.0) * (c.x[i] - x0[i]);
  EXPECT_NEAR(c.ledger.external_work(), w, 1e-13 * std::fabs(w));
  EXPECT_LT(std::fabs(c.residual()), 1e-13 * c.ledger.energy_in());
  EXPECT_LT(std::fabs(c.ledger.relative_residual(c.state())), 1e-13);
}

TEST(EnergyLedger, SpringsCloseToTheShadowTermToRoundOff)
{
  // omega dt of the stiffest mode about 0.5: a residual of a few percent, all of it the
  // shadow term
  for (const double dt : {0.1, 0.05}) {
    Chain c(3, 4.0, 9.0, dt, constant_force);
    c.v = {0.5, 0.0, -0.3};
    c.setup();
    const double e0 = c.state().target();
    double worst = 0.0, worst_gap = 0.0;
    for (int s = 0; s < 4000; s++) {
      c.step();
      worst = std::max(worst, std::fabs(c.residual()));
      worst_gap = std::max(worst_gap, std::fabs(c.residual() - c.shadow_change()));
    }
    EXPECT_LT(worst_gap, 1e-13 * e0) << "dt " << dt;
    EXPECT_GT(worst, 1e-3 * e0) << "dt " << dt << ": the shadow term is there";
    EXPECT_LT(worst, 0.1 * e0) << "dt " << dt;
    EXPECT_LT(worst, 1e-3 * c.ledger.energy_in()) << "dt " << dt;
  }
}

TEST(EnergyLedger, ResidualIsSecondOrderInTheTimeStep)
{
  double worst[2];
  const double steps[2] = {0.04, 0.02};
  for (int k = 0; k < 2; k++) {
    Chain c(3, 4.0, 9.0, steps[k], constant_force);
    c.v = {0.5, 0.0, -0.3};
    c.setup();
    worst[k] = 0.0;
    for (int s = 0; s < (int) (200.0 / steps[k]); s++) {
      c.step();
      worst[k] = std::max(worst[k], std::fabs(c.ledger.relative_residual(c.state())));
    }
  }
  EXPECT_NEAR(worst[0] / worst[1], 4.0, 0.4);
}

TEST(EnergyLedger, TimeVaryingExternalForceStillClosesToTheShadowTerm)
{
  auto pulse = [](int i, double t) { return (1.0 + i) * std::sin(1.3 * t) * std::exp(-0.1 * t); };
  Chain c(3, 4.0, 9.0, 0.05, pulse);
  c.setup();
  double worst_gap = 0.0;
  for (int s = 0; s < 4000; s++) {
    c.step();
    worst_gap = std::max(worst_gap, std::fabs(c.residual() - c.shadow_change()));
  }
  EXPECT_GT(c.ledger.energy_in(), 0.0);
  EXPECT_LT(worst_gap, 1e-12 * c.ledger.energy_in());
  // a sign error in either half kick would leave a residual of the size of the work
  EXPECT_LT(std::fabs(c.ledger.relative_residual(c.state())), 0.05);
}

TEST(EnergyLedger, UnstableTimeStepGrowsByOrdersOfMagnitudeAndStopsTheRun)
{
  // one spring, omega = 1: velocity Verlet is stable for omega dt < 2
  for (const double wdt : {2.2, 2.02}) {
    Chain c(1, 1.0, 0.0, wdt, constant_force);
    c.m[0] = 1.0;
    c.v = {1.0};
    c.setup();
    InstabilityMonitor monitor;
    int stopped_at = -1;
    double at10 = 0.0;
    for (int s = 1; s <= 100 && stopped_at < 0; s++) {
      c.step();
      if (s == 10) at10 = std::fabs(c.ledger.relative_residual(c.state()));
      if (s % 10 == 0 && monitor.check(c.ledger.relative_excess(c.state()))) stopped_at = s;
    }
    EXPECT_GT(stopped_at, 0) << "omega dt " << wdt;
    EXPECT_LE(stopped_at, 40) << "omega dt " << wdt;
    if (wdt == 2.2) EXPECT_GT(at10, 1e3) << "orders of magnitude within 10 steps";
  }
}

TEST(EnergyLedger, MonitorStaysQuietBelowTheBound)
{
  // a smooth start (all modes slow): far below the bound the residual stays small
  Chain c(3, 4.0, 9.0, 0.3, constant_force);    // stiffest omega about 4.6: omega dt 1.4
  c.v = {0.2, 0.1, 0.0};
  c.setup();
  InstabilityMonitor monitor;
  for (int s = 1; s <= 20000; s++) {
    c.step();
    if (s % 10 == 0) ASSERT_FALSE(monitor.check(c.ledger.relative_excess(c.state()))) << s;
  }
}

TEST(EnergyLedger, MonitorNeedsGrowthAndAThreshold)
{
  InstabilityMonitor monitor(0.1);
  EXPECT_FALSE(monitor.check(0.05));
  EXPECT_TRUE(monitor.check(0.2));     // above, and grown
  EXPECT_FALSE(monitor.check(0.15));   // above, but shrinking
  EXPECT_TRUE(monitor.check(NAN));
  EXPECT_TRUE(monitor.check(INFINITY));
}

TEST(EnergyLedger, BrokenBondsEnergyIsNoSignOfInstability)
{
  // bonds that break leave up to their own energy unbooked: a residual of that size is
  // discounted by the monitor, more than it is not
  EnergyLedger ledger;
  LedgerState a;
  a.kinetic = 0.75;
  a.broken = 0.25;    // before the start: in the energy put in (1)
  ledger.begin_run(a);
  ledger.finish_setup(0.0, 0.0, 0.0, 0.0, 0.0);
  LedgerState b = a;
  b.kinetic = 0.25;
  b.broken = 0.25 + 0.8;    // 0.3 more than the kinetic energy lost
  EXPECT_NEAR(ledger.relative_residual(b), 0.3, 1e-15);
  EXPECT_NEAR(ledger.relative_excess(b), -0.5, 1e-15);
  InstabilityMonitor monitor;
  EXPECT_FALSE(monitor.check(ledger.relative_excess(b)));
  b.kinetic = 1.25;    // the intact body gained half of what it had: made by the integration
  EXPECT_NEAR(ledger.relative_excess(b), 0.5, 1e-15);
  EXPECT_TRUE(monitor.check(ledger.relative_excess(b)));
}

TEST(EnergyLedger, ChangesBetweenRunsAreBookedApart)
{
  Chain c(2, 4.0, 9.0, 0.02, constant_force);
  c.v = {0.5, 0.0};
  c.setup();
  for (int s = 0; s < 300; s++) c.step();
  c.ledger.end_run(c.state());
  const double before = c.residual();
  // a velocity command between runs: the kinetic energy jumps
  c.v[1] += 2.0;
  const double jump = 0.5 * c.m[1] * (c.v[1] * c.v[1] - (c.v[1] - 2.0) * (c.v[1] - 2.0));
  c.setup();
  EXPECT_NEAR(c.ledger.between_runs(), jump, 1e-14 * std::fabs(jump));
  EXPECT_NEAR(c.residual(), before, 1e-12);
  double worst_gap = 0.0;
  for (int s = 0; s < 300; s++) {
    c.step();
    worst_gap = std::max(worst_gap, std::fabs(c.residual() - c.shadow_change()));
  }
  EXPECT_LT(worst_gap, 1e-12 * c.ledger.energy_in());
  EXPECT_GE(c.ledger.energy_in(), std::fabs(jump));
}

TEST(EnergyLedger, ProjectileTermsAndRelativeResidualOfNothing)
{
  EnergyLedger ledger;
  LedgerState s;
  double out[pdfrac::LEDGER_SIZE];
  // nothing started: all zero, the relative residual too
  ledger.values(s, out);
  for (double v : out) EXPECT_EQ(v, 0.0);
  ledger.begin_run(s);
  ledger.finish_setup(0.0, 0.0, 0.0, 0.0, 0.0);
  ledger.values(s, out);
  EXPECT_EQ(out[pdfrac::LEDGER_RELATIVE_RESIDUAL], 0.0);

  // a projectile of 10 strikes: it gives 3 to the target by its penalty force (1) and its
  // projection (2), keeps 6, and loses 1 in the contact
  EnergyLedger l2;
  LedgerState a;
  a.projectile_kinetic = 10.0;
  l2.begin_run(a);
  l2.finish_setup(0.0, 0.0, 0.0, 0.0, 0.0);
  StepWork w;
  w.pen_second = 1.0;
  l2.end_step(w);
  LedgerState b;
  b.projectile_kinetic = 6.0;
  b.projection = 2.0;
  b.kinetic = b.kinetic_group = 3.0;
  l2.values(b, out);
  EXPECT_DOUBLE_EQ(out[pdfrac::LEDGER_PROJECTILE_TO_TARGET], 3.0);
  EXPECT_DOUBLE_EQ(out[pdfrac::LEDGER_PROJECTILE_DISSIPATION], 1.0);
  EXPECT_DOUBLE_EQ(out[pdfrac::LEDGER_RESIDUAL], 0.0);
  EXPECT_DOUBLE_EQ(out[pdfrac::LEDGER_ENERGY_IN], 10.0);
  EXPECT_DOUBLE_EQ(out[pdfrac::LEDGER_TARGET], 3.0);
}
