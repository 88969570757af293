/* compute pd/energy/ledger and the monitor of fix PD_LEDGER: the ledger of an elastic NVE
   vibration closes to velocity Verlet's shadow term (O(dt^2)); a crack run books the broken
   bonds' energy and its residual is the O(dt) share those bonds leave; the work of fix
   addforce on a free block is F . displacement; a free oblique impact (fix pd/projectile)
   closes with the projectile's terms; changes between runs are booked apart; a tenfold time
   step ends with the ERROR ('unstable warn': a WARNING), runs above the Silling-Askari bound
   that are stable are not stopped. */

#include "lmp_fixture.h"
#include "projectile_scene.h"

#include "compute.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {

// the vector's elements (1-based as in the doc page)
enum {
  KE = 1,
  ELASTIC,
  CONTACT,
  BROKEN,
  TARGET,
  WORK,
  PKE,
  PPEN,
  PGIVEN,
  PLOST,
  RESIDUAL,
  EIN,
  REL,
  BETWEEN,
  SHADOW,
  MOVE,
  NLEDGER = MOVE
};

// the ledger now, [1..15]
std::vector<double> ledger(LAMMPS *lmp, const std::string &id = "led")
{
  const int icompute = lmp->modify->find_compute(id);
  if (icompute < 0) return {};
  auto c = lmp->modify->compute[icompute];
  c->compute_vector();
  std::vector<double> out(NLEDGER + 1, 0.0);
  for (int k = 1; k <= NLEDGER; k++) out[k] = c->vector[k - 1];
  return out;
}

// a free glass plate, 40 x 20 nodes of 1 mm, vibrating from a smooth velocity field; bonds
// never break
const char *kVibratingPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 40 0 20 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
variable vx atom 0.5*sin(PI*x/0.04)*cos(PI*y/0.02)
variable vy atom 0.3*cos(PI*x/0.04)
velocity all set v_vx v_vy 0 units box
fix nve all nve
compute led all pd/energy/ledger
thermo_style custom step pe ke c_led[11]
thermo_modify norm no
run 0
)";

// a glass plate 50 x 20 mm (0.5 mm nodes) with a pre-crack to its middle, pulled apart by an
// initial velocity field: some hundreds of bonds break within 1000 steps; 'pair' is appended
// to the pair_style line
std::string crack_plate(const std::string &pair = "", bool with_compute = true)
{
  return std::string(R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 100 0 40 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 2440
pair_style pd/bond )") +
         pair + R"(
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.01 0.0201 0.01
variable vy atom 60.0*(y-0.01)
velocity all set 0 v_vy 0 units box
fix nve all nve
)" + (with_compute ? "compute led all pd/energy/ledger\n" : "") +
         "thermo_style custom step pe ke f_PD_FAMILY[2]\nthermo_modify norm no\nrun 0\n";
}

// set the time step to a multiple of the families' stable bound; the runs that follow skip
// their setup ('pre no'), so a setup here (LAMMPS before 2023 gives the fixes a new time step
// only in init)
void timestep_of_bound(LAMMPS *lmp, double frac)
{
  run(lmp, format("timestep %.17g\nrun 0 post no", frac * evaluate(lmp, "f_PD_FAMILY[3]")));
}

// max |residual| and max |residual - shadow| over a run of nsteps, sampled every 'every'
struct Closure {
  double worst, worst_gap, scale;
};
Closure run_and_watch(LAMMPS *lmp, int nsteps, int every)
{
  Closure c{0.0, 0.0, 0.0};
  for (int s = 0; s < nsteps; s += every) {
    run(lmp, "run " + std::to_string(every) + " pre no post no");
    const auto l = ledger(lmp);
    c.worst = std::max(c.worst, std::fabs(l[RESIDUAL]));
    c.worst_gap = std::max(c.worst_gap, std::fabs(l[RESIDUAL] - l[SHADOW]));
    c.scale = l[EIN];
  }
  return c;
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(EnergyLedger, ElementsAreTheTrueEnergiesOfTheThermoSums)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kVibratingPlate);
  timestep_of_bound(lmp, 0.5);
  run(lmp, "run 100");
  const auto l = ledger(lmp);
  // equal node volumes V: kinetic energy and pe are the per-volume sums of thermo
  const double V = 1.0e-6;
  EXPECT_NEAR(l[KE], V * evaluate(lmp, "ke"), 1e-12 * l[KE]);
  EXPECT_NEAR(l[ELASTIC], V * evaluate(lmp, "pe"), 1e-10 * l[ELASTIC]);
  EXPECT_GT(l[ELASTIC], 0.01 * l[KE]);
  EXPECT_EQ(l[CONTACT], 0.0);
  EXPECT_EQ(l[BROKEN], 0.0);
  EXPECT_DOUBLE_EQ(l[TARGET], l[KE] + l[ELASTIC] + l[CONTACT] + l[BROKEN]);
  EXPECT_EQ(l[WORK], 0.0);
  for (int k : {PKE, PPEN, PGIVEN, PLOST, BETWEEN}) EXPECT_EQ(l[k], 0.0) << k;
  EXPECT_DOUBLE_EQ(l[REL], l[RESIDUAL] / l[EIN]);
  EXPECT_GT(l[EIN], 0.0);
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, ElasticVibrationClosesToTheShadowTermAndSecondOrder)
{
  double worst[2];
  const double fracs[2] = {0.5, 0.25};
  for (int k = 0; k < 2; k++) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, kVibratingPlate);
    timestep_of_bound(lmp, fracs[k]);
    const int steps = (int) (1000 / fracs[k]);
    const Closure c = run_and_watch(lmp, steps, steps / 20);
    worst[k] = c.worst / c.scale;
    report(format("vibrating plate, dt = %.2f x bound: max |residual| / energy in = %.3g, "
                  "max |residual - shadow term| / energy in = %.3g",
                  fracs[k], worst[k], c.worst_gap / c.scale));
    EXPECT_LT(worst[k], 1e-3);
    EXPECT_GT(worst[k], 1e-6) << "the O(dt^2) term is there";
    // linear bonds would make the gap round-off; the bonds' geometric nonlinearity leaves
    // far less than the shadow term itself
    EXPECT_LT(c.worst_gap, 1e-3 * c.worst);
    EXPECT_EQ(ledger(lmp)[BROKEN], 0.0);
    pdtest::close_lammps(lmp);
  }
  // O(dt^2): half the step, a quarter of the residual
  EXPECT_NEAR(worst[0] / worst[1], 4.0, 1.0);
}

TEST(EnergyLedger, CrackRunBooksTheBrokenBondsEnergy)
{
  // a bond breaks before it carries force in the step its stretch passes s0: the ledger books
  // with its energy the half kick its force missed (and the share of the shadow term it had),
  // so that the crack run closes to velocity Verlet's shadow term, second order in dt, as a
  // run without breaking does
  double worst[2];
  const double fracs[2] = {0.5, 0.25};
  for (int k = 0; k < 2; k++) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, crack_plate());
    const double broken0 = evaluate(lmp, "f_PD_FAMILY[2]");
    timestep_of_bound(lmp, fracs[k]);
    run(lmp, "run " + std::to_string((int) (1000 / fracs[k])));
    const auto l = ledger(lmp);
    const double nbroken = evaluate(lmp, "f_PD_FAMILY[2]") - broken0;
    worst[k] = std::fabs(l[REL]);
    report(format("crack run, dt = %.2f x bound: %.0f bonds broke holding %.4g J (%.3g of the "
                  "energy in); ",
                  fracs[k], nbroken, l[BROKEN], l[BROKEN] / l[EIN]) +
           format("residual %.3g of the energy in (beyond the shadow term %.3g: %.2g)", l[REL],
                  l[SHADOW] / l[EIN], (l[RESIDUAL] - l[SHADOW]) / l[EIN]));
    EXPECT_GT(nbroken, 300.0);
    EXPECT_GT(l[BROKEN], 0.1 * l[EIN]);
    EXPECT_DOUBLE_EQ(l[TARGET], l[KE] + l[ELASTIC] + l[CONTACT] + l[BROKEN]);
    // the residual is the shadow term (1.1e-3 of the energy in at 0.5 x the bound), to
    // 2.5e-8 measured
    EXPECT_LT(std::fabs(l[RESIDUAL] - l[SHADOW]), 1e-6 * l[EIN]);
    EXPECT_LT(worst[k], 1.5e-3);
    pdtest::close_lammps(lmp);
  }
  // second order: half the step, a quarter of the residual
  EXPECT_NEAR(worst[0] / worst[1], 4.0, 1.0);
}

TEST(EnergyLedger, CrackPulledByAddforceClosesBelowOnePerMille)
{
  // the pre-cracked plate of the rank tests pulled on two rows: the crack grows from the
  // work of fix addforce, and the broken bonds' share stays small against it (in the first
  // 50 steps the shock of the load breaks bonds near the pre-crack before much work is done:
  // their O(dt) share is then 1e-2 of the energy in)
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 80 0 40 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.01 0.02 0.01
region top block INF INF 39 40 INF INF
region bottom block INF INF 0 1 INF INF
region edges block INF INF 3 37 INF INF side out
group top region top
group bottom region bottom
group edges region edges
fix keep edges pd/nofail
fix pull_top top addforce 0.0 1.6e10 0.0
fix pull_bottom bottom addforce 0.0 -1.6e10 0.0
fix nve all nve
compute led all pd/energy/ledger
run 0
)");
  const double broken0 = evaluate(lmp, "f_PD_FAMILY[2]");
  timestep_of_bound(lmp, 0.5);
  double worst = 0.0;
  std::vector<double> l;
  for (int k = 0; k < 16; k++) {
    run(lmp, "run 50 pre no post no");
    l = ledger(lmp);
    worst = std::max(worst, std::fabs(l[REL]));
  }
  const double nbroken = evaluate(lmp, "f_PD_FAMILY[2]") - broken0;
  report(format("crack pulled by addforce, dt = 0.5 x bound: %.0f bonds broke holding %.4g J, "
                "work %.4g J; max |residual| / energy in %.3g, at the end %.3g",
                nbroken, l[BROKEN], l[WORK], worst, l[REL]));
  EXPECT_GT(nbroken, 300.0);
  EXPECT_GT(l[BROKEN], 0.0);
  EXPECT_GT(l[WORK], 0.0);
  EXPECT_LT(std::fabs(l[REL]), 1e-3);
  EXPECT_LT(worst, 0.03);
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, AddforceWorkOnAFreeBlockIsForceTimesDisplacement)
{
  // a constant force density on every node of a free block: a rigid translation, W = F . u,
  // u = a t^2 / 2 for every node, and the kinetic energy gained
  LAMMPS *lmp = pdtest::open_lammps();
  const double fx = 3.0e6, fy = -1.0e6, rho = 2440.0, V = 1.0e-6;
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region block block 0 20 0 10 -0.5 0.5
create_box 1 block
create_atoms 1 region block
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 3.8 0.003
fix nve all nve
)" + format("fix push all addforce %.17g %.17g 0\n", fx, fy) +
               "compute led all pd/energy/ledger\nrun 0\n");
  timestep_of_bound(lmp, 0.5);
  const auto x0 = pdtest::positions(lmp);
  run(lmp, "run 400");
  const auto x1 = pdtest::positions(lmp);
  double w = 0.0;
  for (const auto &kv : x0)
    w += V * (fx * (x1.at(kv.first)[0] - kv.second[0]) + fy * (x1.at(kv.first)[1] - kv.second[1]));
  const double t = 400 * evaluate(lmp, "dt");
  const double analytic = x0.size() * V * (fx * fx + fy * fy) * t * t / (2.0 * rho);
  const auto l = ledger(lmp);
  report(format("free block under addforce: W = %.10g J, F . u = %.10g J, analytic %.10g J, "
                "residual %.3g of the energy in",
                l[WORK], w, analytic, l[REL]));
  EXPECT_NEAR(l[WORK], analytic, 1e-9 * analytic);
  EXPECT_NEAR(l[WORK], w, 1e-9 * analytic);
  EXPECT_NEAR(l[KE], analytic, 1e-9 * analytic);
  EXPECT_LT(std::fabs(l[REL]), 1e-9);
  EXPECT_DOUBLE_EQ(l[EIN], l[WORK]);    // all of it from the force, none cancelled
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, PulledAndHeldBlockClosesWithSetforce)
{
  // one edge held by fix setforce (its work is seen: it changes f), the other pulled by fix
  // addforce: the block stretches and vibrates; W = F . u of the pulled edge (the held nodes
  // do not move) up to the O(dt^2) term
  LAMMPS *lmp = pdtest::open_lammps();
  const double fx = 2.0e9, V = 1.0e-6;
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region block block 0 30 0 10 -0.5 0.5
create_box 1 block
create_atoms 1 region block
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
region left block INF 3 INF INF INF INF
region right block 27 INF INF INF INF INF
group left region left
group right region right
fix nve all nve
fix hold left setforce 0 0 0
)" + format("fix pull right addforce %.17g 0 0\n", fx) +
               "compute led all pd/energy/ledger\nrun 0\n");
  timestep_of_bound(lmp, 0.5);
  const auto x0 = pdtest::positions(lmp);
  run(lmp, "run 1500");
  const auto x1 = pdtest::positions(lmp);
  double w = 0.0;
  for (const auto &kv : x0)
    if (kv.second[0] > 0.027) w += V * fx * (x1.at(kv.first)[0] - kv.second[0]);
  const auto l = ledger(lmp);
  report(format("held and pulled block: W = %.8g J, F . u of the pulled nodes = %.8g J, "
                "residual %.3g of the energy in (shadow term %.3g)",
                l[WORK], w, l[REL], l[SHADOW] / l[EIN]));
  EXPECT_GT(l[ELASTIC], 0.1 * l[TARGET]);
  EXPECT_NEAR(l[WORK], w, 1e-3 * std::fabs(w));
  EXPECT_LT(std::fabs(l[REL]), 1e-3);
  EXPECT_LT(std::fabs(l[RESIDUAL] - l[SHADOW]), 1e-2 * std::fabs(l[RESIDUAL]) + 1e-9 * l[EIN]);
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, FixMoveGripsSupplyTheirEnergy)
{
  // a bar held at one end and pulled at the other at a constant speed by fix move: the grips'
  // energy is their nodes' kinetic energy change minus the work of the bonds on them
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region block block 0 40 0 8 -0.5 0.5
create_box 1 block
create_atoms 1 region block
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
region left block INF 3 INF INF INF INF
region right block 37 INF INF INF INF INF
group left region left
group right region right
group grips union left right
group body subtract all grips
fix nve body nve
compute led all pd/energy/ledger
run 0
)");
  // (fix move allows no change of the time step after it)
  timestep_of_bound(lmp, 0.5);
  run(lmp, "fix hold left move linear 0 0 0\nfix pull right move linear 0.5 0.1 0 units box\nrun 0");
  double worst = 0.0, worst_gap = 0.0;
  std::vector<double> l;
  for (int k = 0; k < 20; k++) {
    run(lmp, "run 100 pre no post no");
    l = ledger(lmp);
    worst = std::max(worst, std::fabs(l[REL]));
    worst_gap = std::max(worst_gap, std::fabs(l[RESIDUAL] - l[SHADOW]) / l[EIN]);
  }
  report(format("bar pulled by fix move: grips gave %.6g J (target %.6g J, elastic %.6g J); max "
                "|residual| / energy in %.3g, beyond the shadow term %.3g",
                l[MOVE], l[TARGET], l[ELASTIC], worst, worst_gap));
  EXPECT_EQ(l[WORK], 0.0);
  EXPECT_GT(l[MOVE], 0.5 * l[TARGET]);
  EXPECT_GT(l[ELASTIC], 0.1 * l[TARGET]);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst_gap, 1e-6);
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, FreeObliqueImpactClosesWithTheProjectile)
{
  // a steel sphere strikes the unbreakable glass plate obliquely, with the projection contact
  // and with a stiff penalty shell that the nodes never pass (no projection)
  struct Case {
    const char *contact;
    double vx, vz, limit;
  };
  const Case cases[] = {{"contact project", 80.0, -150.0, 1e-3},
                        {"contact penalty 3.0e10 2.0e-4", 15.0, -20.0, 1e-4}};
  for (const Case &c : cases) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, pdtest::projectile_plate(1.0e6) +
                 format("fix p all pd/projectile 2.5e-3 -0.002 0 0.00552 %.9g 0 %.9g density 7850 ",
                        c.vx, c.vz) +
                 c.contact + "\ncompute led all pd/energy/ledger\nrun 0\n");
    timestep_of_bound(lmp, 0.5);
    const auto l0 = ledger(lmp);
    double worst = 0.0, worst_gap = 0.0;
    std::vector<double> l;
    for (int k = 0; k < 30; k++) {
      run(lmp, "run 50 pre no post no");
      l = ledger(lmp);
      worst = std::max(worst, std::fabs(l[REL]));
      worst_gap = std::max(worst_gap, std::fabs(l[RESIDUAL] - l[SHADOW]) / l[EIN]);
    }
    report(format("oblique impact: projectile energy %.4g -> %.4g J, given to the target %.4g J, "
                  "lost in the contact %.3g J; ",
                  l0[PKE], l[PKE] + l[PPEN], l[PGIVEN], l[PLOST]) +
           format("residual at the end %.3g of the energy in, max %.3g during the impact (max "
                  "%.3g beyond the shadow term)",
                  l[REL], worst, worst_gap) +
           " (" + c.contact + ")");
    EXPECT_DOUBLE_EQ(l0[EIN], l0[PKE]);
    EXPECT_GT(l[PGIVEN], 0.1 * l0[PKE]) << c.contact;
    EXPECT_LT(l[PKE], 0.9 * l0[PKE]) << c.contact;
    // during the impact the large contact forces make a large shadow term
    EXPECT_LT(std::fabs(l[REL]), c.limit) << c.contact;
    EXPECT_LT(worst_gap, c.limit) << c.contact;
    EXPECT_LT(worst, 10.0 * c.limit) << c.contact;
    // the projection is inelastic, the penalty shell elastic
    EXPECT_GT(l[PLOST], -1e-4 * l[EIN]) << c.contact;
    if (c.limit < 1e-3) EXPECT_LT(std::fabs(l[PLOST]), 1e-4 * l[EIN]) << c.contact;
    pdtest::close_lammps(lmp);
  }
}

TEST(EnergyLedger, ChangesBetweenRunsAreBookedApart)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kVibratingPlate);
  timestep_of_bound(lmp, 0.5);
  run(lmp, "run 200");
  const auto before = ledger(lmp);
  // twice the velocities between runs: the kinetic energy becomes four times what it was
  run(lmp, "variable v2x atom 2.0*vx\nvariable v2y atom 2.0*vy\nvelocity all set v_v2x v_v2y 0 "
           "units box\nrun 0");
  const auto after = ledger(lmp);
  EXPECT_NEAR(after[BETWEEN], 3.0 * before[KE], 1e-12 * before[KE]);
  EXPECT_NEAR(after[RESIDUAL], before[RESIDUAL], 1e-12 * after[EIN]);
  EXPECT_NEAR(after[EIN], before[EIN] + 3.0 * before[KE], 1e-12 * after[EIN]);
  run(lmp, "run 400");
  const auto end = ledger(lmp);
  EXPECT_EQ(end[BETWEEN], after[BETWEEN]);
  EXPECT_LT(std::fabs(end[REL]), 1e-3);
  EXPECT_LT(std::fabs(end[RESIDUAL] - end[SHADOW]), 1e-3 * std::fabs(end[RESIDUAL]));
  // a run the ledger did not follow (no compute, the monitor off) starts it again
  run(lmp, "thermo_style custom step pe ke\nuncompute led\nrun 10\ncompute led all pd/energy/ledger\nrun 0");
  const auto restarted = ledger(lmp);
  EXPECT_EQ(restarted[BETWEEN], 0.0);
  EXPECT_EQ(restarted[RESIDUAL], 0.0);
  EXPECT_DOUBLE_EQ(restarted[EIN], restarted[TARGET]);
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, TenfoldTimestepEndsWithAnError)
{
  // no compute: pair_style pd/bond's ledger watches the run on its own
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, crack_plate("", false));
  timestep_of_bound(lmp, 10.0);
  const std::string err = error_of(lmp, "run 200");
  report("10 x the bound: " + err);
  EXPECT_NE(err.find("Pair style pd/bond: the run is unstable at step 10: the energy ledger's "
                     "residual"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("times the energy put in (timestep"), std::string::npos) << err;
  EXPECT_NE(err.find("stable bound"), std::string::npos) << err;
  EXPECT_NE(err.find("lower the timestep (e.g. timestep $(0.8*f_PD_FAMILY[3]))"),
            std::string::npos)
      << err;
  pdtest::close_lammps(lmp);
}

TEST(EnergyLedger, UnstableWarnGivesOneWarning)
{
  const std::string log = "pdfrac_test_ledger_warn.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  run(lmp, crack_plate("unstable warn", false));
  timestep_of_bound(lmp, 10.0);
  EXPECT_EQ(error_of(lmp, "run 40"), "");
  pdtest::close_lammps(lmp);
  std::ifstream in(log);
  std::string line;
  int warnings = 0;
  while (std::getline(in, line))
    if (line.rfind("WARNING: Pair style pd/bond: the run is unstable at step", 0) == 0) warnings++;
  std::remove(log.c_str());
  EXPECT_EQ(warnings, 1);
}

TEST(EnergyLedger, StableRunsAboveTheBoundAreNotStopped)
{
  // the Silling-Askari bound is sufficient: this plate's modes are stable up to about 1.6
  // times it; the monitor stops only runs that make energy
  struct Case {
    double frac;
    bool stops;
  };
  for (const Case c : {Case{0.9, false}, Case{1.05, false}, Case{1.2, false}, Case{1.5, false},
                       Case{1.7, true}, Case{2.0, true}}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, kVibratingPlate);
    timestep_of_bound(lmp, c.frac);
    const std::string err = error_of(lmp, "run 1000");
    const auto l = ledger(lmp);
    report(format("vibrating plate at %.2f x the bound: ", c.frac) +
           (err.empty() ? format("runs through, residual %.3g of the energy in", l[REL])
                        : err.substr(0, err.find(" (timestep"))));
    if (c.stops)
      EXPECT_NE(err.find("the energy ledger's residual"), std::string::npos) << c.frac << err;
    else
      EXPECT_EQ(err, "") << c.frac;
    pdtest::close_lammps(lmp);
  }
  // and a crack run, whose broken bonds leave a residual of a tenth of the energy put in
  for (const double frac : {1.05, 1.2}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, crack_plate("", false));
    timestep_of_bound(lmp, frac);
    EXPECT_EQ(error_of(lmp, "run 1500"), "") << frac;
    pdtest::close_lammps(lmp);
  }
}
