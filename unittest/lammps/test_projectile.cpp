/* fix pd/projectile: a rigid sphere striking a 3D glass plate (20 x 20 x 3 nodes, 1 mm).
   Conservation of the total momentum every step (oblique impact, both contact laws); a slow
   impact on an unbreakable plate rebounds with a restitution coefficient <= 1 and the total
   energy does not grow; a 1 km/s impact perforates without NaN and with no node inside the
   sphere at the end of any step; at 1e5 m/s (2 and 2.9 radii per step, sub-stepped contact)
   and at ordinary speeds the sphere's energy plus what it gave the target never exceeds the
   impact energy, and what the projection gave is what the target received; the perforation
   time is the exit at the flight line, at the step the recorded trajectory crosses it, for
   oblique and normal strikes and a given plane; restart and several runs continue the same
   trajectory; malformed commands (non-finite numbers, no time integrator) stop with an
   ERROR. */

#include "lmp_fixture.h"
#include "projectile_scene.h"

#include "atom.h"
#include "fix_pd_projectile.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {

constexpr double kRadius = 2.5e-3, kSteel = 7850.0, kVolume = 1.0e-9;
const double kSphereMass = kSteel * 4.0 / 3.0 * pdtest::kPi * kRadius * kRadius * kRadius;

// plate 20 x 20 x 3 mm (projectile_scene.h); G0 given (huge = unbreakable)
std::string plate(double G0)
{
  return pdtest::projectile_plate(G0);
}

// the projectile, centre (x0, 0, z0), velocity (vx, 0, vz), and the per-step diagnostics
std::string projectile(double x0, double z0, double vx, double vz, const std::string &extra = "")
{
  return format("fix p all pd/projectile %.9g %.9g 0 %.9g %.9g 0 ", kRadius, x0, z0, vx) +
         format("%.9g density %.9g ", vz, kSteel) + extra + R"(
compute vf all property/atom vfrac
variable px atom mass*vx*c_vf
variable py atom mass*vy*c_vf
variable pz atom mass*vz*c_vf
compute P all reduce sum v_px v_py v_pz
variable sx equal f_p[1]
variable sy equal f_p[2]
variable sz equal f_p[3]
variable dist atom sqrt((x-v_sx)^2+(y-v_sy)^2+(z-v_sz)^2)
compute dmin all reduce min v_dist
compute ke all ke
compute pe all pe
)";
}

// columns of the per-step record (fix ave/time every step): target momentum, sphere centre,
// velocity and kinetic energy, target ke and pe (energy densities summed), closest node,
// nodes in contact, perforated, residual speed, perforation time, penalty energy, energy the
// projection gave the target and its dissipation
// clang-format off
enum Col {
  STEP, PX, PY, PZ, SX, SY, SZ, VX, VY, VZ, KEP, KE, PE, DMIN, NCONTACT, PERF, VRES, TPERF,
  UPEN, EPROJ, DPROJ, NCOL
};
// clang-format on

// run nsteps with a record of every step; returns one row per step
std::vector<std::vector<double>> record(LAMMPS *lmp, int nsteps, const std::string &name)
{
  const std::string file = "pdfrac_test_projectile_" + name + ".txt";
  run(lmp, "fix rec all ave/time 1 1 1 c_P[1] c_P[2] c_P[3] f_p[1] f_p[2] f_p[3] f_p[4] f_p[5] "
           "f_p[6] f_p[12] c_ke c_pe c_dmin f_p[10] f_p[13] f_p[14] f_p[15] f_p[16] f_p[17] "
           "f_p[18] format \" %.17g\" file " +
               file + "\nrun " + std::to_string(nsteps) + "\nunfix rec\n");
  std::vector<std::vector<double>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    double value;
    while (ss >> value) row.push_back(value);
    if (row.size() == NCOL) rows.push_back(row);
  }
  std::remove(file.c_str());
  return rows;
}

double total_momentum(const std::vector<double> &row, int k)
{
  return row[PX + k] + kSphereMass * row[VX + k];
}

// target kinetic + strain energy, projectile kinetic energy, penalty shell energy
double total_energy(const std::vector<double> &row)
{
  return kVolume * (row[KE] + row[PE]) + row[KEP] + row[UPEN];
}

// largest change of the total momentum over the record, relative to |P| at the start
double momentum_drift(const std::vector<std::vector<double>> &rows, const double p0[3])
{
  const double norm = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  double worst = 0.0;
  for (const auto &row : rows)
    for (int k = 0; k < 3; k++) worst = std::max(worst, std::fabs(total_momentum(row, k) - p0[k]));
  return worst / norm;
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(Projectile, ObliqueImpactConservesMomentumEveryStep)
{
  for (const std::string contact : {"contact project", "contact penalty 1.0e9 2.0e-4"}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, plate(3.8) + projectile(-0.002, 0.00502, 80.0, -150.0, contact) +
                 "timestep 2.0e-8\nrun 0\n");
    const double p0[3] = {kSphereMass * 80.0, 0.0, -kSphereMass * 150.0};
    const auto rows = record(lmp, 600, "momentum");
    ASSERT_EQ(rows.size(), 601u);    // the first row is the start of the run
    int contact_steps = 0;
    double max_transfer = 0.0, closest = HUGE_VAL;
    for (const auto &row : rows) {
      contact_steps += row[NCONTACT] > 0.0;
      closest = std::min(closest, row[DMIN]);
      max_transfer = std::max(max_transfer, std::fabs(row[PZ]) / std::fabs(p0[2]));
    }
    const double drift = momentum_drift(rows, p0);
    report(format("oblique impact 170 m/s, ", 0) + contact +
           format(": %.0f contact steps, target got up to %.3f of the momentum, total momentum "
                  "drift %.3g (relative)",
                  contact_steps, max_transfer, drift));
    EXPECT_GT(contact_steps, 50) << "the sphere must be in contact for the test to mean something";
    EXPECT_GT(max_transfer, 0.05);
    EXPECT_LT(drift, 1.0e-13);
    EXPECT_GE(closest, kRadius * (1.0 - 1.0e-12)) << "a node ended a step inside the sphere";
    pdtest::close_lammps(lmp);
  }
}

// in 2D (periodic in z by construction) the sphere is a disk in the plane: it strikes a
// plate edge-on, and the momentum of disk + plate is conserved to round-off
TEST(Projectile, TwoDimensionalImpactConservesMomentum)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block -10 10 0 6 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all density 2440
set group all volume 1.0e-6
pair_style pd/bond
pair_coeff * * 72.0e9 3.8 0.003
fix nve all nve
fix p all pd/projectile 0.0025 0 0.00852 0 0 -100 0 mass 0.05
compute vf all property/atom vfrac
variable py atom mass*vy*c_vf
variable px atom mass*vx*c_vf
compute P all reduce sum v_px v_py
variable ptx equal c_P[1]+0.05*f_p[4]
variable pty equal c_P[2]+0.05*f_p[5]
variable hit equal f_p[10]
fix most all ave/time 1 1 1 v_hit mode scalar ave running
timestep 5.0e-8
thermo_style custom step v_ptx v_pty f_p[5] f_most
run 400
)");
  const double p0 = -0.05 * 100.0;
  const double ptx = evaluate(lmp, "v_ptx"), pty = evaluate(lmp, "v_pty");
  const double vy = evaluate(lmp, "f_p[5]");
  report(format("2D disk at 100 m/s: vy -100 -> %.5g m/s; total momentum (%.3g, %.8g) of %.3g", vy,
                ptx, pty, p0));
  EXPECT_GT(vy, -99.0) << "the disk must have been slowed by the plate";
  EXPECT_GT(evaluate(lmp, "f_most"), 0.0) << "nodes must have been in contact";
  EXPECT_LT(std::fabs(ptx), 1e-13 * std::fabs(p0));
  EXPECT_NEAR(pty, p0, 1e-13 * std::fabs(p0));
  pdtest::close_lammps(lmp);
}

TEST(Projectile, SlowImpactOnElasticPlateRebounds)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, plate(1.0e9) + projectile(0.0005, 0.00502, 0.0, -10.0) + "timestep 5.0e-8\nrun 0\n");
  const auto rows = record(lmp, 500, "rebound");
  ASSERT_EQ(rows.size(), 501u);
  const double target_mass = 1200 * 2440.0 * kVolume;
  const auto &last = rows.back();
  ASSERT_EQ(last[NCONTACT], 0.0) << "the contact must be over";
  const double v_target_after = last[PZ] / target_mass;
  const double restitution = (last[VZ] - v_target_after) / 10.0;    // approach speed 10 m/s
  const double e0 = 0.5 * kSphereMass * 100.0;
  double emax = 0.0;
  for (const auto &row : rows) emax = std::max(emax, total_energy(row));
  const double e_end = total_energy(last);
  report(format("slow impact 10 m/s on an unbreakable plate: rebound %.4g m/s, restitution %.4f, "
                "energy change %.3g (relative), largest excursion %.3g",
                last[VZ], restitution, (e_end - e0) / e0, (emax - e0) / e0));
  EXPECT_GT(last[VZ], 0.0) << "the sphere must rebound";
  EXPECT_GT(restitution, 0.0);
  EXPECT_LE(restitution, 1.0);
  EXPECT_LE(e_end, e0);
  EXPECT_LE(emax, e0 * (1.0 + 1.0e-6));
  EXPECT_GT(e_end, 0.5 * e0) << "the contact must not dissipate most of the energy";
  pdtest::close_lammps(lmp);
}

// the penalty shell (stiff, thin) with the projection as backstop: the sphere starts outside
// the shell; the energy, the shell's potential included, never grows
TEST(Projectile, SlowImpactWithPenaltyShellRebounds)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, plate(1.0e9) + projectile(0.0005, 0.00525, 0.0, -10.0, "contact penalty 1.0e10 5.0e-5") +
               "timestep 5.0e-8\nrun 0\n");
  const auto rows = record(lmp, 1200, "penalty");
  ASSERT_EQ(rows.size(), 1201u);
  const double target_mass = 1200 * 2440.0 * kVolume;
  const auto &last = rows.back();
  const double restitution = (last[VZ] - last[PZ] / target_mass) / 10.0;
  const double e0 = 0.5 * kSphereMass * 100.0;
  double emax = 0.0, upen_max = 0.0;
  for (const auto &row : rows) {
    emax = std::max(emax, total_energy(row));
    upen_max = std::max(upen_max, row[UPEN]);
  }
  const double e_end = total_energy(last);
  report(format("slow impact 10 m/s, penalty shell: rebound %.4g m/s, restitution %.4f, energy "
                "change %.3g, largest excursion %.3g, largest shell energy %.3g of the impact "
                "energy",
                last[VZ], restitution, (e_end - e0) / e0, (emax - e0) / e0, upen_max / e0));
  EXPECT_GT(upen_max, 1.0e-3 * e0) << "the shell must carry part of the contact";
  EXPECT_GT(last[VZ], 0.0);
  EXPECT_LE(restitution, 1.0);
  EXPECT_LE(e_end, e0);
  EXPECT_LE(emax, e0 * (1.0 + 1.0e-6));
  pdtest::close_lammps(lmp);
}

TEST(Projectile, FastImpactPerforatesWithNoNodeInside)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, plate(3.8) + projectile(0.0, 0.00502, 300.0, -1000.0) + "timestep 2.0e-8\nrun 0\n");
  const auto rows = record(lmp, 700, "perforation");
  ASSERT_EQ(rows.size(), 701u);
  double worst_gap = HUGE_VAL;
  int contact_steps = 0;
  for (const auto &row : rows) {
    for (const double value : row) ASSERT_TRUE(std::isfinite(value)) << "step " << row[STEP];
    worst_gap = std::min(worst_gap, row[DMIN] - kRadius);
    contact_steps += row[NCONTACT] > 0.0;
  }
  const auto &last = rows.back();
  const double v0 = std::sqrt(300.0 * 300.0 + 1000.0 * 1000.0);
  report(format("1044 m/s impact: %.0f contact steps, residual speed %.5g m/s, closest node "
                "%.3g m outside the sphere (R = 2.5 mm)",
                contact_steps, last[VRES], worst_gap));
  EXPECT_GT(contact_steps, 20);
  EXPECT_GE(worst_gap, -1.0e-12 * kRadius);
  EXPECT_EQ(last[PERF], 1.0);
  EXPECT_GT(last[VRES], 0.3 * v0);
  EXPECT_LT(last[VRES], v0);
  EXPECT_NEAR(evaluate(lmp, "f_p[11]"), last[VRES], 0.01 * v0) << "little debris after exit";
  for (const auto &kv : pdtest::positions(lmp))
    for (const double c : kv.second) ASSERT_TRUE(std::isfinite(c));
  pdtest::close_lammps(lmp);
}

TEST(Projectile, SeveralRunsAndRestartContinueTheTrajectory)
{
  const std::string head = plate(3.8) + projectile(0.0, 0.00502, 0.0, -200.0);
  const std::string file = "pdfrac_test_projectile.restart";
  LAMMPS *straight = pdtest::open_lammps();
  run(straight, head + "timestep 2.0e-8\nrun 300\n");
  LAMMPS *split = pdtest::open_lammps();
  run(split, head + "timestep 2.0e-8\nrun 100\nrun 100\nwrite_restart " + file + "\n");
  EXPECT_GT(evaluate(split, "f_p[10]"), 0.0) << "the restart must be written during contact";
  pdtest::close_lammps(split);
  LAMMPS *second = pdtest::open_lammps();
  run(second,
      "read_restart " + file + "\ntimestep 2.0e-8\nfix nve all nve\n" +
          format("fix p all pd/projectile %.9g 0 0 0.1 0 0 0 density %.9g\n", kRadius, kSteel) +
          "run 100\n");
  double worst = 0.0;
  for (int k = 1; k <= 6; k++) {
    const std::string e = "f_p[" + std::to_string(k) + "]";
    worst = std::max(worst, std::fabs(evaluate(straight, e) - evaluate(second, e)) /
                                (k <= 3 ? kRadius : 200.0));
  }
  report(format("run 300 vs run 100 + run 100 + restart + run 100: projectile state differs by "
                "%.3g (relative)",
                worst));
  EXPECT_LT(worst, 1.0e-12);
  EXPECT_LT(evaluate(straight, "f_p[11]"), 199.0) << "the sphere must have slowed down";
  pdtest::close_lammps(straight);
  pdtest::close_lammps(second);
  std::remove(file.c_str());
}

TEST(Projectile, OverlapYesPushesStartingNodesOut)
{
  LAMMPS *lmp = pdtest::open_lammps();
  // sphere centre 1 mm above the top layer: nodes of the top layer start inside
  run(lmp,
      plate(3.8) + projectile(0.0, 0.0035, 0.0, -10.0, "overlap yes") + "timestep 2.0e-8\nrun 0\n");
  const auto rows = record(lmp, 5, "overlap");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_GT(rows[1][NCONTACT], 0.0);
  for (const auto &row : rows) EXPECT_GE(row[DMIN], kRadius * (1.0 - 1e-12));
  pdtest::close_lammps(lmp);
}

/* ---------------------------------------------------------------------- */

namespace {
const std::string kGood = "0.0025 0 0 0.01 0 0 -100 ";
std::string error_for(const std::string &args, bool with_run = false)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg =
      error_of(lmp, plate(3.8) + "fix p all pd/projectile " + args + (with_run ? "\nrun 0" : ""));
  pdtest::close_lammps(lmp);
  return msg;
}
}    // namespace

TEST(ProjectileErrors, ControlInputRuns)
{
  EXPECT_EQ(error_for(kGood + "mass 5.0e-4 contact project overlap no perforation 0.001", true),
            "");
  EXPECT_EQ(error_for(kGood + "density 7850 contact penalty 1e9 1e-4", true), "");
}

TEST(ProjectileErrors, MissingArguments)
{
  EXPECT_NE(error_for("0.0025 0 0 0.01 0 0").find("expected 'fix ID group pd/projectile R x y z"),
            std::string::npos);
  EXPECT_NE(error_for(kGood).find("needs 'mass M' or 'density rho'"), std::string::npos);
  EXPECT_NE(error_for(kGood + "mass").find("keyword 'mass' expects a positive value"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 contact penalty 1e9").find("'penalty K h'"),
            std::string::npos);
}

TEST(ProjectileErrors, NonPositiveRadiusOrMass)
{
  EXPECT_NE(error_for("0 0 0 0.01 0 0 -100 mass 1").find("radius R = 0 must be positive"),
            std::string::npos);
  EXPECT_NE(error_for("-1e-3 0 0 0.01 0 0 -100 mass 1").find("radius R = -1e-3 must be positive"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 0").find("mass = 0 must be positive"), std::string::npos);
  EXPECT_NE(error_for(kGood + "density -7850").find("density = -7850 must be positive"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 density 2").find("only one of 'mass' and 'density'"),
            std::string::npos);
}

TEST(ProjectileErrors, BadKeywords)
{
  EXPECT_NE(error_for(kGood + "mass 1 speed 3").find("unknown keyword 'speed'"), std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 contact glue").find("contact 'glue' unknown"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 contact penalty -1 1e-4").find("must both be positive"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 overlap maybe").find("overlap 'maybe', expected yes or no"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 perforation -1").find("perforation distance -1 must be"),
            std::string::npos);
}

// the sphere has no periodic images; a group without nodes would never be struck
TEST(ProjectileErrors, PeriodicTargetAndEmptyGroup)
{
  LAMMPS *lmp = pdtest::open_lammps();
  std::string periodic = plate(3.8);
  periodic.replace(periodic.find("boundary s s s"), 14, "boundary p p s");
  EXPECT_NE(error_of(lmp, periodic + "fix p all pd/projectile " + kGood + "mass 1\nrun 0")
                .find("non-periodic boundaries"),
            std::string::npos);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  EXPECT_NE(error_of(lmp, plate(3.8) + "group none empty\nfix p none pd/projectile " + kGood +
                              "mass 1\nrun 0")
                .find("group none has no nodes to strike"),
            std::string::npos);
  pdtest::close_lammps(lmp);
}

TEST(ProjectileErrors, SphereStartingInsideTheTarget)
{
  const std::string msg = error_for("0.0025 0 0 0.0035 0 0 -100 mass 1", true);
  EXPECT_NE(msg.find("nodes of group all lie inside the sphere at the start"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("'overlap yes'"), std::string::npos);
}

TEST(ProjectileErrors, RequiresAtomStylePeri)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg = error_of(lmp, R"(
units lj
atom_style atomic
region box block 0 2 0 2 0 2
create_box 1 box
fix p all pd/projectile 1 0 0 5 0 0 -1 mass 1
)");
  EXPECT_NE(msg.find("requires atom_style peri"), std::string::npos) << msg;
  pdtest::close_lammps(lmp);
}

TEST(Projectile, PerforationIsReportedOnceAcrossRuns)
{
  const std::string logfile = "pdfrac_test_projectile_perforation.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(logfile);
  run(lmp,
      plate(3.8) + projectile(0.0, 0.00502, 0.0, -1000.0) + "timestep 2.0e-8\nrun 400\nrun 300\n");
  const double residual = evaluate(lmp, "f_p[14]"), when = evaluate(lmp, "f_p[15]");
  pdtest::close_lammps(lmp);
  std::ifstream in(logfile);
  std::string line, reported;
  int count = 0;
  while (std::getline(in, line))
    if (line.find("fix pd/projectile p: perforation at step") != std::string::npos) {
      count++;
      reported = line;
    }
  std::remove(logfile.c_str());
  EXPECT_EQ(count, 1) << "the perforation must be reported exactly once";
  EXPECT_NE(reported.find(format("residual speed %.8g", residual)), std::string::npos) << reported;
  EXPECT_GT(when, 0.0);
  EXPECT_LT(when, 700 * 2.0e-8);
}

/* ---------------------------------------------------------------------- */
/* energy: the sphere's kinetic energy plus the energy the projection gave the target
   (f_p[17]) never exceeds the impact energy; the dissipation f_p[18] (the sphere's loss minus
   what the target got) is not negative beyond velocity Verlet's O(dt^2) */

namespace {

struct EnergyFigures {
  double e0, ke_end, delivered, dissipation, worst_excess, worst_dissipation, worst_ledger;
  int contact_steps;
};

// e0: the impact energy; ledger: compare f_p[17] with the target's own energy change
// (kinetic + elastic, thermo ke and pe times the node volume), for an unbreakable target
EnergyFigures energy_figures(const std::vector<std::vector<double>> &rows, double e0)
{
  EnergyFigures e{
      e0, rows.back()[KEP], rows.back()[EPROJ], rows.back()[DPROJ], -HUGE_VAL, HUGE_VAL, 0.0, 0};
  const double target0 = kVolume * (rows.front()[KE] + rows.front()[PE]);
  for (const auto &row : rows) {
    e.worst_excess = std::max(e.worst_excess, (row[KEP] + row[EPROJ] + row[UPEN] - e0) / e0);
    e.worst_dissipation = std::min(e.worst_dissipation, row[DPROJ] / e0);
    const double target = kVolume * (row[KE] + row[PE]) - target0;
    e.worst_ledger = std::max(e.worst_ledger, std::fabs(target - row[EPROJ]) / e0);
    e.contact_steps += row[NCONTACT] > 0.0;
  }
  return e;
}

std::string describe(const EnergyFigures &e)
{
  return format("impact energy %.8g J, final sphere KE %.8g J, delivered by the projection "
                "%.8g J, dissipated %.6g J (%.3g of the impact energy); ",
                e.e0, e.ke_end, e.delivered, e.dissipation, e.dissipation / e.e0) +
         format("largest excess of KE + delivered over the impact energy %.3g, lowest "
                "dissipation %.3g (relative), %.0f contact steps",
                e.worst_excess, e.worst_dissipation, e.contact_steps);
}

}    // namespace

// 1e5 m/s: 2 and 2.9 radii per step. The sphere used to pass over the nodes (2.9: no contact
// at all) or push the ones it had passed backwards, gaining energy (2: 101038 m/s out); the
// contact is now sub-stepped, and the residual speed does not depend on the time step
TEST(Projectile, HypervelocityImpactNeverGainsEnergy)
{
  const double v0 = 1.0e5, e0 = 0.5 * kSphereMass * v0 * v0;
  std::vector<double> residual;
  for (const double dt : {5.0e-8, 7.33e-8, 5.0e-9}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp,
        plate(3.8) + projectile(0.0, 0.00502, 0.0, -v0) + format("timestep %.9g\nrun 0\n", dt));
    const int nsteps = static_cast<int>(std::ceil(1.6e-7 / dt));
    const auto rows = record(lmp, nsteps, "hypervelocity");
    ASSERT_EQ(rows.size(), static_cast<size_t>(nsteps + 1));
    const EnergyFigures e = energy_figures(rows, e0);
    const double p0[3] = {0.0, 0.0, -kSphereMass * v0};
    const double drift = momentum_drift(rows, p0);
    report(format("1e5 m/s, dt %.3g s (%.3g radii per step): ", dt, v0 * dt / kRadius) +
           describe(e) +
           format("; residual speed %.8g m/s, momentum drift %.3g", rows.back()[VRES], drift));
    EXPECT_GT(e.contact_steps, 0) << "the sphere must not pass over the plate";
    EXPECT_LE(e.worst_excess, 1.0e-12) << "the sphere gained energy";
    EXPECT_GE(e.worst_dissipation, -1.0e-6);
    EXPECT_LT(rows.back()[KEP], 0.95 * e0) << "the plate must slow the sphere down";
    EXPECT_EQ(rows.back()[PERF], 1.0);
    EXPECT_LT(rows.back()[VRES], v0);
    EXPECT_LT(drift, 1.0e-13);
    residual.push_back(rows.back()[VRES]);
    pdtest::close_lammps(lmp);
  }
  // sub-steps of R/20: the same residual speed at 2, 2.9 and 0.2 radii per step
  EXPECT_NEAR(residual[0], residual[2], 0.002 * v0);
  EXPECT_NEAR(residual[1], residual[2], 0.002 * v0);
}

// 200 m/s on a breakable and an unbreakable plate, 170 m/s oblique, and the penalty shell:
// the energy never grows; on the unbreakable plate f_p[17] is the target's own energy change
// (thermo ke and pe), to velocity Verlet's accuracy
TEST(Projectile, OrdinaryImpactsEnergyBalance)
{
  struct Scene {
    const char *name;
    double G0, x0, z0, vx, vz;
    const char *extra;
    int steps;
  };
  const Scene scenes[] = {
      {"200 m/s, unbreakable", 1.0e9, 0.0, 0.00502, 0.0, -200.0, "", 800},
      {"200 m/s, G0 3.8", 3.8, 0.0, 0.00502, 0.0, -200.0, "", 800},
      {"170 m/s oblique, G0 3.8", 3.8, -0.002, 0.00502, 80.0, -150.0, "", 600},
      {"200 m/s, penalty shell, unbreakable", 1.0e9, 0.0, 0.00525, 0.0, -200.0,
       "contact penalty 1.0e10 5.0e-5", 800},
  };
  for (const Scene &sc : scenes) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, plate(sc.G0) + projectile(sc.x0, sc.z0, sc.vx, sc.vz, sc.extra) +
                 "timestep 2.0e-8\nrun 0\n");
    const auto rows = record(lmp, sc.steps, "ordinary");
    const double e0 = 0.5 * kSphereMass * (sc.vx * sc.vx + sc.vz * sc.vz);
    const EnergyFigures e = energy_figures(rows, e0);
    // the total: sphere, shell, target (kinetic + elastic) and the projection's dissipation
    double worst_total = 0.0;
    for (const auto &row : rows)
      worst_total = std::max(worst_total, std::fabs(total_energy(row) + row[DPROJ] - e0) / e0);
    report(std::string(sc.name) + ": " + describe(e) +
           format("; target energy - delivered: %.3g, total energy drift %.3g (relative)",
                  e.worst_ledger, worst_total));
    EXPECT_GT(e.contact_steps, 50);
    EXPECT_LE(e.worst_excess, 1.0e-12) << "the sphere gained energy";
    EXPECT_GE(e.worst_dissipation, -1.0e-5);
    EXPECT_GT(e.dissipation, 0.0);
    // (with the shell, the target also receives the penalty forces' work)
    if (sc.G0 > 1.0e6 && std::string(sc.extra).empty())
      EXPECT_LT(e.worst_ledger, 1.0e-3) << "f_p[17] is not what the target received";
    if (sc.G0 > 1.0e6) EXPECT_LT(worst_total, 1.0e-3);
    pdtest::close_lammps(lmp);
  }
}

// the energy ledger's interface equals the output vector, and the penalty force densities
// handed out are those added to the nodes: their sum times the node volume is the opposite of
// the shell's force on the sphere (f_p[7..9] while no node is projected)
TEST(Projectile, EnergyLedgerInterface)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, plate(1.0e9) + projectile(0.0005, 0.00506, 0.0, -10.0, "contact penalty 1.0e10 5.0e-5") +
               "timestep 5.0e-8\nrun 0\n");
  const int ifix = lmp->modify->find_fix("p");
  ASSERT_GE(ifix, 0);
  auto *fix = dynamic_cast<LAMMPS_NS::FixPDProjectile *>(lmp->modify->fix[ifix]);
  ASSERT_NE(fix, nullptr);
  int shell_only = 0, checked_projection = 0;
  for (int step = 0; step < 300; step++) {
    run(lmp, "run 1 pre no post no\n");
    EXPECT_DOUBLE_EQ(fix->kinetic_energy(), evaluate(lmp, "f_p[12]"));
    EXPECT_DOUBLE_EQ(fix->penalty_energy(), evaluate(lmp, "f_p[16]"));
    EXPECT_DOUBLE_EQ(fix->projection_energy(), evaluate(lmp, "f_p[17]"));
    const auto &nodes = fix->penalty_nodes();
    const auto &fpen = fix->penalty_node_forces();
    ASSERT_EQ(fpen.size(), 3 * nodes.size());
    double sum[3] = {0.0, 0.0, 0.0};
    for (size_t n = 0; n < nodes.size(); n++)
      for (int k = 0; k < 3; k++) sum[k] += fpen[3 * n + k] * lmp->atom->vfrac[nodes[n]];
    if (evaluate(lmp, "f_p[17]") == 0.0 && !nodes.empty()) {
      // nothing projected yet: f_p[7..9] is the shell's force alone
      EXPECT_EQ(static_cast<double>(nodes.size()), evaluate(lmp, "f_p[10]"));
      for (int k = 0; k < 3; k++)
        EXPECT_NEAR(sum[k], -evaluate(lmp, "f_p[" + std::to_string(7 + k) + "]"),
                    1.0e-12 * std::fabs(sum[2]));
      shell_only++;
    }
    checked_projection += fix->projection_energy() > 0.0;
  }
  report(format("ledger interface: %.0f steps with the shell alone, %.0f after projections; "
                "projection energy %.6g J, penalty energy %.6g J at the end",
                shell_only, checked_projection, fix->projection_energy(), fix->penalty_energy()));
  EXPECT_GT(shell_only, 5);
  EXPECT_GT(checked_projection, 5) << "the projection must act as a backstop";
  pdtest::close_lammps(lmp);
}

/* ---------------------------------------------------------------------- */
/* perforation: the back face is the farthest node along the flight direction among those
   within R of the flight line (the nodes in the sphere's path), not of the whole target */

namespace {

// the first recorded step at which the sphere moves forward along n and its trailing point
// has passed the plane n.x = back + D; -1 if none
int crossing_step(const std::vector<std::vector<double>> &rows, const double n[3], double back)
{
  for (size_t s = 0; s < rows.size(); s++) {
    const auto &r = rows[s];
    const double along = r[SX] * n[0] + r[SY] * n[1] + r[SZ] * n[2];
    const double forward = r[VX] * n[0] + r[VY] * n[1] + r[VZ] * n[2];
    if (forward > 0.0 && along - kRadius > back) return static_cast<int>(s);
  }
  return -1;
}

// the time the trailing point crosses the plane, interpolated between the recorded steps
double crossing_time(const std::vector<std::vector<double>> &rows, const double n[3], double back,
                     double dt)
{
  const int s = crossing_step(rows, n, back);
  if (s <= 0) return -1.0;
  auto gap = [&](const std::vector<double> &r) {
    return r[SX] * n[0] + r[SY] * n[1] + r[SZ] * n[2] - kRadius - back;
  };
  const double g0 = gap(rows[s - 1]), g1 = gap(rows[s]);
  return (s - 1 + g0 / (g0 - g1)) * dt;
}

struct BackFaces {
  double near_line, whole;    // the farthest node along n: within R of the line, of all nodes
};

BackFaces back_faces(LAMMPS *lmp, const double c0[3], const double n[3])
{
  BackFaces b{-HUGE_VAL, -HUGE_VAL};
  for (const auto &kv : pdtest::positions(lmp)) {
    const double *x = kv.second.data();
    const double r[3] = {x[0] - c0[0], x[1] - c0[1], x[2] - c0[2]};
    const double along = r[0] * n[0] + r[1] * n[1] + r[2] * n[2];
    const double lateral2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - along * along;
    const double nx = x[0] * n[0] + x[1] * n[1] + x[2] * n[2];
    b.whole = std::max(b.whole, nx);
    if (lateral2 <= kRadius * kRadius) b.near_line = std::max(b.near_line, nx);
  }
  return b;
}

}    // namespace

// 30 degrees from the normal on a 24 mm wide, 4 mm thick plate, flight line through the
// plate's centre: the whole plate's extent along the path puts the back face 4.9 mm beyond
// the exit point at the flight line
TEST(Projectile, ObliquePerforationTimeIsTheExitAtTheFlightLine)
{
  const double dt = 2.0e-8, speed = 1500.0, angle = 30.0 * pdtest::kPi / 180.0;
  const double n[3] = {std::sin(angle), 0.0, -std::cos(angle)};
  const double z0 = 0.0035 + kRadius + 1.0e-4;    // 0.1 mm above the top node layer
  const double s0 = (z0 - 0.002) / std::cos(angle);
  const double c0[3] = {-s0 * n[0], 0.0, 0.002 - s0 * n[2]};
  for (const double offset : {0.0, 5.0e-4}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, pdtest::projectile_plate(3.8, 12, 6, 4) +
                 projectile(c0[0], c0[2], speed * n[0], speed * n[2],
                            format("perforation %.9g", offset)) +
                 format("timestep %.9g\nrun 0\n", dt));
    const BackFaces b = back_faces(lmp, c0, n);
    const auto rows = record(lmp, 700, "oblique");
    const int s = crossing_step(rows, n, b.near_line + offset);
    const int s_whole = crossing_step(rows, n, b.whole + offset);
    const double t_exact = crossing_time(rows, n, b.near_line + offset, dt);
    report(format("30 degree strike at 1500 m/s, D = %.3g mm: back face %.4g mm (near the "
                  "flight line) and %.4g mm (whole plate) along the path; ",
                  offset * 1e3, b.near_line * 1e3, b.whole * 1e3) +
           format("perforation reported at %.6g us, trajectory crosses at step %.0f (%.6g us, "
                  "interpolated %.6g us); the whole plate's face at step %.0f",
                  rows.back()[TPERF] * 1e6, s, s * dt * 1e6, t_exact * 1e6, s_whole));
    EXPECT_GT(b.whole - b.near_line, 0.0035) << "the test must tell the two faces apart";
    ASSERT_GT(s, 0) << "the sphere must perforate the plate";
    EXPECT_EQ(rows.back()[PERF], 1.0);
    EXPECT_NEAR(rows.back()[TPERF], s * dt, 0.01 * dt) << "not the step the trajectory crosses";
    EXPECT_NEAR(rows.back()[TPERF], t_exact, dt);
    EXPECT_NEAR(rows.back()[VRES],
                std::sqrt(rows[s][VX] * rows[s][VX] + rows[s][VY] * rows[s][VY] +
                          rows[s][VZ] * rows[s][VZ]),
                1.0e-9 * speed);
    EXPECT_TRUE(s_whole < 0 || s_whole > s + 10);
    pdtest::close_lammps(lmp);
  }
}

// a normal strike: the perforation is reported at the very step the recorded trajectory
// crosses the back face (an off-by-one-step report fails), with that step's speed; and with
// 'perforation plane' a given plane (here the back face's, 0.2 mm lower) is used instead
TEST(Projectile, NormalPerforationIsReportedAtTheCrossingStep)
{
  const double dt = 2.0e-8;
  const double n[3] = {0.0, 0.0, -1.0};
  for (const std::string extra : {"", "perforation plane 0 0 3.0e-4 0 0 -1"}) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, plate(3.8) + projectile(0.0, 0.00502, 0.0, -1000.0, extra) +
                 format("timestep %.9g\nrun 0\n", dt));
    const double c0[3] = {0.0, 0.0, 0.00502};
    const double back = extra.empty() ? back_faces(lmp, c0, n).near_line : -3.0e-4;
    const auto rows = record(lmp, 700, "normal");
    const int s = crossing_step(rows, n, back);
    report(format("normal strike at 1000 m/s: back face at z = %.4g mm, crossed at step %.0f; "
                  "perforation reported at step %.6g, residual speed %.8g m/s",
                  -back * 1e3, s, rows.back()[TPERF] / dt, rows.back()[VRES]) +
           (extra.empty() ? "" : " (" + extra + ")"));
    ASSERT_GT(s, 0);
    EXPECT_NEAR(rows.back()[TPERF], s * dt, 1.0e-3 * dt);
    EXPECT_EQ(rows[s][PERF], 1.0);
    EXPECT_EQ(rows[s - 1][PERF], 0.0);
    EXPECT_DOUBLE_EQ(rows.back()[VRES], std::fabs(rows[s][VZ]));
    if (extra.empty()) EXPECT_DOUBLE_EQ(back, -0.0005);
    pdtest::close_lammps(lmp);
  }
}

/* ---------------------------------------------------------------------- */

// utils::numeric of 29 Sep 2021 returns inf for 1e400 (vz -1e400 ran to z = -inf); every
// number is checked, and the message names it
TEST(ProjectileErrors, NonFiniteNumbersAreNamed)
{
  struct Row {
    std::string args, what;
  };
  const std::string m = " mass 5.0e-4";
  const Row rows[] = {
      {"1e400 0 0 0.01 0 0 -100" + m, "radius R must be a finite number, got 1e400"},
      {"0.0025 nan 0 0.01 0 0 -100" + m, "centre x must be a finite number, got nan"},
      {"0.0025 0 -inf 0.01 0 0 -100" + m, "centre y must be a finite number, got -inf"},
      {"0.0025 0 0 1e999 0 0 -100" + m, "centre z must be a finite number, got 1e999"},
      {"0.0025 0 0 0.01 inf 0 -100" + m, "velocity vx must be a finite number, got inf"},
      {"0.0025 0 0 0.01 0 1e309 -100" + m, "velocity vy must be a finite number, got 1e309"},
      {"0.0025 0 0 0.01 0 0 -1e400" + m, "velocity vz must be a finite number, got -1e400"},
      {kGood + "mass 1e400", "mass M must be a finite number, got 1e400"},
      {kGood + "density nan", "density rho must be a finite number, got nan"},
      {kGood + "mass 1 contact penalty 1e400 1e-4",
       "contact penalty stiffness K must be a finite number, got 1e400"},
      {kGood + "mass 1 contact penalty 1e9 inf",
       "contact penalty shell thickness h must be a finite number, got inf"},
      {kGood + "mass 1 perforation 1e400", "perforation distance D must be a finite number"},
      {kGood + "mass 1 perforation plane 0 0 nan 0 0 -1",
       "perforation plane z must be a finite number, got nan"},
      {kGood + "mass 1 perforation plane 0 0 0 0 0 -1e400",
       "perforation plane nz must be a finite number"},
      // finite numbers whose products overflow
      {"1e200 0 0 1e201 0 0 -100 density 7850", "is not a finite number"},
      {"0.0025 0 0 0.01 0 0 -1e200" + m, "kinetic energy 1/2 M v^2"},
  };
  for (const Row &row : rows) {
    const std::string msg = error_for(row.args);
    EXPECT_NE(msg.find(row.what), std::string::npos) << row.args << "\n  -> " << msg;
    EXPECT_NE(msg.find("Fix pd/projectile"), std::string::npos) << msg;
  }
  EXPECT_NE(error_for(kGood + "mass 1 perforation plane 0 0 0 0 0 0")
                .find("perforation plane normal (0 0 0) must be a nonzero vector"),
            std::string::npos);
  EXPECT_NE(error_for(kGood + "mass 1 perforation plane 0 0 0 0 0").find("'plane x y z nx ny nz'"),
            std::string::npos);
}

// without a time integrator on the target the nodes never move: the sphere bounced off a
// rigid wall. All of the target unintegrated is an ERROR (no fix nve, or one on another
// group); a part of it (a clamped frame) a WARNING
TEST(ProjectileErrors, TargetWithoutTimeIntegration)
{
  const std::string sphere = "fix p all pd/projectile " + kGood + "mass 5.0e-4\nrun 0\n";
  for (const std::string integrator : {std::string(""),
                                       std::string("region far block 20 30 20 30 20 30 units box\n"
                                                   "group far region far\nfix nve far nve"),
                                       std::string("fix nve all nve\nunfix nve")}) {
    LAMMPS *lmp = pdtest::open_lammps();
    const std::string msg =
        error_of(lmp, pdtest::projectile_plate(3.8, 10, 10, 3, integrator) + sphere);
    EXPECT_NE(msg.find("no time integrator acts on the 1200 nodes of target group all"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("a time integrator (fix nve) must act on the target group"),
              std::string::npos);
    pdtest::close_lammps(lmp);
  }
  // the integrator defined after the fix counts, and one of another style (nve/limit) too
  LAMMPS *lmp = pdtest::open_lammps();
  EXPECT_EQ(error_of(lmp, pdtest::projectile_plate(3.8, 10, 10, 3, "") +
                              "fix p all pd/projectile " + kGood +
                              "mass 5.0e-4\nfix lim all nve/limit 1e-4\nrun 0\n"),
            "");
  pdtest::close_lammps(lmp);
  // a part of the target not integrated
  const std::string logfile = "pdfrac_test_projectile_unintegrated.log";
  lmp = pdtest::open_lammps_logged(logfile);
  run(lmp, pdtest::projectile_plate(3.8, 10, 10, 3,
                                    "region inner block -9 9 -9 9 INF INF\ngroup inner region "
                                    "inner\nfix nve inner nve") +
               sphere + "run 0\n");
  pdtest::close_lammps(lmp);
  std::ifstream in(logfile);
  std::string line;
  int warnings = 0;
  while (std::getline(in, line))
    if (line.find("Fix pd/projectile p: 228 of the 1200 nodes of target group all are "
                  "not moved by any time integrator") != std::string::npos)
      warnings += line.find("WARNING") == std::string::npos ? 1 : 100;
  std::remove(logfile.c_str());
  EXPECT_EQ(warnings, 1) << "the partial integration (a clamp) must be logged, once, no WARNING";
}

// a flight line that misses the target: no perforation can be detected, said at setup
TEST(ProjectileErrors, FlightLineMissingTheTargetIsReported)
{
  const std::string logfile = "pdfrac_test_projectile_miss.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(logfile);
  run(lmp, plate(3.8) + "fix p all pd/projectile 0.0025 0.02 0 0.01 0 0 -100 mass 5e-4\nrun 0\n");
  pdtest::close_lammps(lmp);
  std::ifstream in(logfile);
  std::string line;
  bool warned = false;
  while (std::getline(in, line))
    warned |= line.find("no node of group all lies ahead of the sphere within R of its flight "
                        "line: perforation will not be detected") != std::string::npos;
  std::remove(logfile.c_str());
  EXPECT_TRUE(warned);
}
