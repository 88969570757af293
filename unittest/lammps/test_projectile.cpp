/* fix pd/projectile: a rigid sphere striking a 3D glass plate (20 x 20 x 3 nodes, 1 mm).
   Conservation of the total momentum every step (oblique impact, both contact laws); a slow
   impact on an unbreakable plate rebounds with a restitution coefficient <= 1 and the total
   energy does not grow; a 1 km/s impact perforates without NaN and with no node inside the
   sphere at the end of any step; restart and several runs continue the same trajectory;
   malformed commands stop with an ERROR. */

#include "lmp_fixture.h"
#include "projectile_scene.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// columns of the per-step record (fix ave/time every step)
enum Col { STEP, PX, PY, PZ, VX, VY, VZ, KEP, KE, PE, DMIN, NCONTACT, PERF, VRES, UPEN, NCOL };

// run nsteps with a record of every step; returns one row per step
std::vector<std::vector<double>> record(LAMMPS *lmp, int nsteps, const std::string &name)
{
  const std::string file = "pdfrac_test_projectile_" + name + ".txt";
  run(lmp, "fix rec all ave/time 1 1 1 c_P[1] c_P[2] c_P[3] f_p[4] f_p[5] f_p[6] f_p[12] "
           "c_ke c_pe c_dmin f_p[10] f_p[13] f_p[14] f_p[16] format \" %.17g\" file " +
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
