/* pair_style pd/lps compat lps against LAMMPS's own peri/lps on identical input: forces,
   dilatation, energy and pressure of a deformed periodic block (peri/lps's weighted volume
   across the periodic boundary included), its short-range force under compression, and a
   trajectory in which bonds break by peri/lps's node critical stretch with alpha > 0. */

#include "deformed_block.h"
#include "lmp_fixture.h"

#include "atom.h"
#include "force.h"
#include "lammps.h"
#include "pair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::run;

namespace {

const char *kCoeff = "14.0e9 11.0e9 0.0015001";

std::string peri(double s00, double alpha)
{
  return "pair_style peri/lps\npair_coeff * * " + std::string(kCoeff) + " " +
         format("%.17g %.17g\n", s00, alpha);
}

std::string compat(double s00, double alpha, const std::string &extra = "")
{
  return "pair_style pd/lps compat lps" + extra + "\npair_coeff * * raw " + std::string(kCoeff) +
         " " + format("%.17g %.17g\n", s00, alpha);
}

// pd/lps's dilatation by atom ID
std::map<long, double> pd_dilatation(LAMMPS *lmp)
{
  int dim = 0;
  const double *theta = (const double *) lmp->force->pair->extract("theta", dim);
  std::map<long, double> out;
  for (int i = 0; i < lmp->atom->nlocal; i++) out[(long) lmp->atom->tag[i]] = theta[i];
  return out;
}

double max_abs(const std::map<long, double> &a)
{
  double m = 0.0;
  for (const auto &kv : a) m = std::max(m, std::fabs(kv.second));
  return m;
}

}    // namespace

TEST(CompatLPS, PeriodicBlockForcesDilatationEnergyAndPressureArePeriLps)
{
  LAMMPS *lps = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  run(lps, pdtest::deformed_block(peri(0.5, 0.0) + "compute dil all dilatation/atom\n", 0.0002) +
               "run 0\n");
  run(pd, pdtest::deformed_block(compat(0.5, 0.0), 0.0002));
  const auto fa = pdtest::forces(lps), fb = pdtest::forces(pd);
  ASSERT_EQ(fa.size(), 1000u);
  const double df = pdtest::max_relative_difference(fa, fb);
  EXPECT_LT(df, 1e-10);
  const auto ta = pdtest::per_atom_compute(lps, "dil"), tb = pd_dilatation(pd);
  ASSERT_EQ(tb.size(), 1000u);
  double dt = 0.0;
  for (const auto &kv : ta) dt = std::max(dt, std::fabs(kv.second - tb.at(kv.first)));
  dt /= max_abs(ta);
  EXPECT_LT(dt, 1e-10);
  // the test sees peri/lps's periodic weighted volume: compat none gives other dilatations
  LAMMPS *plain = pdtest::open_lammps();
  run(plain, pdtest::deformed_block("pair_style pd/lps volume pmb\npair_coeff * * raw " +
                             std::string(kCoeff) + " 0.5\n",
                         0.0002));
  const auto tc = pd_dilatation(plain);
  double dplain = 0.0;
  for (const auto &kv : ta) dplain = std::max(dplain, std::fabs(kv.second - tc.at(kv.first)));
  EXPECT_GT(dplain / max_abs(ta), 1e-2);
  const double pe = evaluate(lps, "pe");
  EXPECT_GT(pe, 0.0);
  EXPECT_NEAR(evaluate(pd, "pe"), pe, 1e-10 * pe);
  const double press = evaluate(lps, "press");
  EXPECT_NEAR(evaluate(pd, "press"), press, 1e-10 * std::fabs(press));
  pdtest::report(format("compat lps against peri/lps, periodic 10^3 block: forces %.3g, "
                        "dilatation %.3g (compat none differs by %.3g)",
                        df, dt, dplain / max_abs(ta)));
  pdtest::close_lammps(lps);
  pdtest::close_lammps(pd);
  pdtest::close_lammps(plain);
}

// compressed by 12 %: nearest neighbours come within 0.9 of their reference distance
TEST(CompatLPS, ShortRangeForcesArePeriLpsUnderCompression)
{
  LAMMPS *lps = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  LAMMPS *nocontact = pdtest::open_lammps();
  run(lps, pdtest::deformed_block(peri(0.05, 0.0), -0.12));
  run(pd, pdtest::deformed_block(compat(0.05, 0.0), -0.12));
  run(nocontact, pdtest::deformed_block(compat(0.05, 0.0, " contact none"), -0.12));
  const auto fa = pdtest::forces(lps), fb = pdtest::forces(pd), fc = pdtest::forces(nocontact);
  EXPECT_LT(pdtest::max_relative_difference(fa, fb), 1e-10);
  EXPECT_GT(pdtest::max_relative_difference(fa, fc), 1e-2);
  const double press = evaluate(lps, "press");
  EXPECT_NEAR(evaluate(pd, "press"), press, 1e-10 * std::fabs(press));
  pdtest::close_lammps(lps);
  pdtest::close_lammps(pd);
  pdtest::close_lammps(nocontact);
}

// s00 below the imposed stretch: bonds break during the run by the node rule (alpha > 0:
// each node's s0 tracked bond by bond; alpha = 0: the uniform threshold)
void expect_trajectory_is_peri_lps(double alpha)
{
  LAMMPS *lps = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  const std::string tail = "fix nve all nve\ntimestep 1.0e-8\nrun 60\n";
  run(lps, pdtest::deformed_block(peri(0.0004, alpha), 0.0005) + "compute dmg all damage/atom\n" +
               tail);
  run(pd, pdtest::deformed_block(compat(0.0004, alpha), 0.0005) + tail);
  const double broken = evaluate(pd, "f_PD_FAMILY[2]");
  EXPECT_GT(broken, 0.0) << "the test needs broken bonds";
  const auto dmg = pdtest::per_atom_compute(lps, "dmg");
  double maxdmg = 0.0;
  for (const auto &kv : dmg) maxdmg = std::max(maxdmg, kv.second);
  EXPECT_GT(maxdmg, 0.0);
  const auto xa = pdtest::positions(lps), xb = pdtest::positions(pd);
  const auto fa = pdtest::forces(lps), fb = pdtest::forces(pd);
  const double df = pdtest::max_relative_difference(fa, fb);
  EXPECT_LT(df, 1e-9);
  double dx = 0.0;
  for (const auto &kv : xa)
    for (int d = 0; d < 3; d++) dx = std::max(dx, std::fabs(kv.second[d] - xb.at(kv.first)[d]));
  EXPECT_LT(dx, 1e-12);    // metres; the spacing is 5e-4
  pdtest::report(format("compat lps against peri/lps, alpha %g, 60 steps with %g bonds broken: "
                        "forces %.3g, positions %.3g m",
                        alpha, broken, df, dx));
  pdtest::close_lammps(lps);
  pdtest::close_lammps(pd);
}

TEST(CompatLPS, TrajectoryWithBreakingIsPeriLps)
{
  expect_trajectory_is_peri_lps(0.25);
}

TEST(CompatLPS, TrajectoryWithBreakingAtAUniformThresholdIsPeriLps)
{
  expect_trajectory_is_peri_lps(0.0);
}

/* ----------------------------------------------------------------------
   pair_style pd/lps/omp: 1 against 2 threads on the block pulled past s00 (bonds break),
   Silling's order and compat lps with alpha > 0 (the node state summed over threads)
------------------------------------------------------------------------- */

namespace {
struct ThreadRun {
  double broken, pe, press;
  std::map<long, std::vector<double>> x;
};

ThreadRun run_on_threads(int nthreads, const std::string &pair_lines)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, format("package omp %g\nsuffix omp\n", nthreads));
  run(lmp, pdtest::deformed_block(pair_lines, 0.0005) +
               "fix nve all nve\ntimestep 1.0e-8\nthermo_style custom step pe press\nrun 60\n");
  EXPECT_EQ(std::string(lmp->force->pair_style), "pd/lps/omp");
  ThreadRun r{evaluate(lmp, "f_PD_FAMILY[2]"), evaluate(lmp, "pe"), evaluate(lmp, "press"),
              pdtest::positions(lmp)};
  pdtest::close_lammps(lmp);
  return r;
}

void expect_threads_agree(const std::string &pair_lines, const char *what)
{
  const ThreadRun one = run_on_threads(1, pair_lines), two = run_on_threads(2, pair_lines);
  EXPECT_GT(one.broken, 0.0) << "the test needs broken bonds";
  EXPECT_EQ(one.broken, two.broken);
  EXPECT_NEAR(two.pe, one.pe, 1e-10 * std::fabs(one.pe));
  EXPECT_NEAR(two.press, one.press, 1e-10 * std::fabs(one.press));
  const double dx = pdtest::max_difference(one.x, two.x);
  EXPECT_LT(dx, 1e-14);    // metres; the spacing is 5e-4
  pdtest::report(std::string("pd/lps/omp 1 vs 2 threads, ") + what + ": " +
                 format("%g bonds broken on both, pe differs by %.3g relative, positions by "
                        "%.3g m",
                        one.broken, std::fabs(two.pe - one.pe) / std::fabs(one.pe), dx));
}
}    // namespace

TEST(PairPDLPSOMP, OneAndTwoThreadsGiveTheSameRun)
{
  expect_threads_agree("pair_style pd/lps volume pmb\npair_coeff * * raw " + std::string(kCoeff) +
                           " 0.0004\n",
                       "Silling's order");
}

TEST(PairPDLPSOMP, OneAndTwoThreadsGiveTheSameCompatRun)
{
  expect_threads_agree(compat(0.0004, 0.25), "compat lps, alpha 0.25");
}
