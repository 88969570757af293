/* contact laws (core/contact_law.h) in LAMMPS: two nodes of pair_style pd/bond pressed
   together feel each law's analytic force, pe and the ledger's contact energy are its
   energy; fix pd/projectile's penalty shell with the Hertz law gives its analytic force on
   one node, and the old 'penalty K h' is the quadratic law bit for bit; the law and its
   coefficients survive write_restart/read_restart; the energy ledger closes in contact runs
   with the Hertz law; pd/bond/omp follows pd/bond with it. */

#include "colliding_plates.h"
#include "lmp_fixture.h"
#include "projectile_scene.h"

#include "compute.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {

// the ledger's elements (doc/compute_pd_energy_ledger.rst), 1-based
enum { L_CONTACT = 3, L_PPEN = 8, L_RESIDUAL = 11, L_EIN = 12, L_REL = 13 };

double ledger(LAMMPS *lmp, int element)
{
  return pdtest::compute_vector(lmp, "led", element);
}

// two bodies of two nodes 1 mm apart on the x axis, bonded (horizon 1.5 mm); the inner
// nodes 2 and 3 are 2.5 mm apart (no bond) and touch when the bodies are moved together.
// Volumes 1 mm^3 (left) and 2 mm^3 (right); the raw micromodulus c0 = 1.6e22. The contact
// distance of nodes 2 and 3 is min(0.9 x 2.5 mm, 1.35 x the largest node spacing 2^(1/3) mm)
const double kV1 = 1.0e-9, kV2 = 2.0e-9, kC0 = 1.6e22, kHorizon = 1.5e-3;

// the inner nodes r apart, the bodies moved rigidly (their bonds keep their length)
std::string place_bodies(double r)
{
  return format("set atom 1 x %.17g\nset atom 2 x %.17g\nset atom 3 x %.17g\n", -0.5 * r - 1e-3,
                -0.5 * r, 0.5 * r) +
         format("set atom 4 x %.17g\n", 0.5 * r + 1e-3);
}

std::string two_nodes(const std::string &contact)
{
  return "units si\ndimension 3\nboundary f f f\natom_style peri\natom_modify map array\n"
         "region box block -0.006 0.006 -0.005 0.005 -0.005 0.005 units box\n"
         "create_box 1 box\ncreate_atoms 1 single -0.00225 0 0 units box\n"
         "create_atoms 1 single -0.00125 0 0 units box\n"
         "create_atoms 1 single 0.00125 0 0 units box\n"
         "create_atoms 1 single 0.00225 0 0 units box\n" +
         format("group left id 1 2\ngroup right id 3 4\nset group left volume %.17g\n"
                "set group right volume %.17g\n",
                kV1, kV2) +
         "set group all density 2440\npair_style pd/bond " + contact +
         format("\npair_coeff * * raw %.17g %.17g 0.0005\n", kC0, kHorizon) +
         "neighbor 0.0005 bin\ncompute led all pd/energy/ledger\nrun 0\n";
}

double contact_distance()
{
  return std::min(0.9 * 2.5e-3, 1.35 * std::cbrt(kV2));
}

struct Law {
  const char *keyword;    // pair_style pd/bond's contact ...
  double (*force)(double overlap);
  double (*energy)(double overlap);
};

const double kK = 2.0e8, kE = 3.8e10, kQ = 4.0e12;
double r_eff()
{
  const double r1 = 0.5 * std::cbrt(kV1), r2 = 0.5 * std::cbrt(kV2);
  return r1 * r2 / (r1 + r2);
}

const Law kLaws[] = {
    {"contact pmb", [](double x) { return 15.0 * kC0 * kV1 * kV2 * x / kHorizon; },
     [](double x) { return 7.5 * kC0 * kV1 * kV2 * x * x / kHorizon; }},
    {"contact linear 2.0e8", [](double x) { return kK * x; },
     [](double x) { return 0.5 * kK * x * x; }},
    {"contact hertz 3.8e10",
     [](double x) { return 4.0 / 3.0 * kE * std::sqrt(r_eff()) * std::pow(x, 1.5); },
     [](double x) { return 8.0 / 15.0 * kE * std::sqrt(r_eff()) * std::pow(x, 2.5); }},
    {"contact quadratic 4.0e12", [](double x) { return kQ * x * x; },
     [](double x) { return kQ * x * x * x / 3.0; }},
};

}    // namespace

TEST(ContactLaws, TwoNodesPressedTogetherFeelTheLawsForce)
{
  for (const Law &law : kLaws) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, two_nodes(law.keyword));
    for (double r : {1.65e-3, 1.5e-3}) {
      run(lmp, place_bodies(r) + "run 0\n");
      const double overlap = contact_distance() - r;
      const double F = law.force(overlap), U = law.energy(overlap);
      const auto f = pdtest::forces(lmp);
      // force densities F / V, pushing the nodes apart along x
      EXPECT_NEAR(f.at(2)[0], -F / kV1, 1e-12 * F / kV1) << law.keyword << " r = " << r;
      EXPECT_NEAR(f.at(3)[0], F / kV2, 1e-12 * F / kV2) << law.keyword << " r = " << r;
      EXPECT_LT(std::fabs(f.at(1)[0]), 1e-12 * F / kV1) << "only the inner nodes touch";
      EXPECT_LT(std::fabs(f.at(4)[0]), 1e-12 * F / kV2);
      for (long id : {1L, 2L, 3L, 4L})
        for (int k = 1; k < 3; k++) EXPECT_EQ(f.at(id)[k], 0.0);
      // pe: energies per volume, half of U on each node; the ledger: U itself
      const double pe = 0.5 * U / kV1 + 0.5 * U / kV2;
      EXPECT_NEAR(evaluate(lmp, "pe"), pe, 1e-12 * pe) << law.keyword;
      EXPECT_NEAR(ledger(lmp, L_CONTACT), U, 1e-12 * U) << law.keyword;
      report(format("two nodes at %.3g mm (overlap %.3g mm): F = %.6g N, U = %.6g J (", r * 1e3,
                    overlap * 1e3, F, U) +
             law.keyword + ")");
    }
    // apart: no force
    run(lmp, place_bodies(2.0e-3) + "run 0\n");
    const auto f = pdtest::forces(lmp);
    EXPECT_LT(std::fabs(f.at(2)[0]), 1.0) << law.keyword;    // the bonds' round-off
    EXPECT_EQ(ledger(lmp, L_CONTACT), 0.0) << law.keyword;
    pdtest::close_lammps(lmp);
  }
}

// the law and its coefficient come back from the restart file: the same forces
TEST(ContactLaws, LawSurvivesRestart)
{
  const std::string file = "pdfrac_test_contact_law_restart.bin";
  for (const char *contact :
       {"contact hertz 3.8e10", "contact linear 2.0e8", "contact pmb", "contact none"}) {
    LAMMPS *first = pdtest::open_lammps();
    run(first, two_nodes(contact) + place_bodies(1.6e-3) + "run 0\nwrite_restart " + file + "\n");
    const auto before = pdtest::forces(first);
    pdtest::close_lammps(first);
    LAMMPS *second = pdtest::open_lammps();
    run(second, "read_restart " + file + "\nrun 0\n");
    const auto after = pdtest::forces(second);
    for (long id : {1L, 2L, 3L, 4L}) EXPECT_EQ(after.at(id)[0], before.at(id)[0]) << contact;
    if (std::string(contact) != "contact none") EXPECT_LT(after.at(2L)[0], -1.0e6) << contact;
    pdtest::close_lammps(second);
  }
  std::remove(file.c_str());
}

namespace {
// a plate of 4 x 4 x 2 nodes (z = 0.5, 1.5 mm) and a sphere at rest above the top node at
// (0.5, 0.5) mm, its centre at R + h - overlap above it: only that node is in the shell (its
// neighbours are more than R + h from the centre)
const double kR = 2.5e-3, kH = 2.0e-4;

LAMMPS *sphere_on_a_node(const std::string &contact, double overlap)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, pdtest::projectile_plate(1.0e12, 2, 2, 2) +
               format("fix p all pd/projectile %.17g 0.0005 0.0005 %.17g 0 0 0 mass 0.5 ", kR,
                      1.5e-3 + kR + kH - overlap) +
               contact + "\nrun 0\n");
  return lmp;
}
}    // namespace

TEST(ContactLaws, PenaltyShellWithHertzGivesItsForceOnOneNode)
{
  const double E = 5.0e10;
  for (double overlap : {0.4 * kH, 0.9 * kH}) {
    LAMMPS *lmp = sphere_on_a_node(format("contact penalty hertz %.17g %.17g", E, kH), overlap);
    // R_eff: the shell's outer radius R + h against a flat node
    const double F = 4.0 / 3.0 * E * std::sqrt(kR + kH) * std::pow(overlap, 1.5);
    const double U = 8.0 / 15.0 * E * std::sqrt(kR + kH) * std::pow(overlap, 2.5);
    EXPECT_EQ(evaluate(lmp, "f_p[10]"), 1.0) << "one node in the shell";
    EXPECT_NEAR(evaluate(lmp, "f_p[9]"), F, 1e-12 * F);    // on the sphere, up
    EXPECT_NEAR(evaluate(lmp, "f_p[7]"), 0.0, 1e-12 * F);
    EXPECT_NEAR(evaluate(lmp, "f_p[16]"), U, 1e-12 * U);
    // on the node (force density), down
    double fz = 0.0;
    for (const auto &kv : pdtest::forces(lmp)) fz += kv.second[2];
    EXPECT_NEAR(fz * 1.0e-9, -F, 1e-9 * F);
    report(format("sphere R = %.3g mm on one node, Hertz E* = %.3g Pa, overlap %.3g mm: F = "
                  "%.6g N, U = %.6g J",
                  kR * 1e3, E, overlap * 1e3, F, U));
    pdtest::close_lammps(lmp);
  }
}

// 'penalty K h' (the only form before there were laws) is 'penalty quadratic K h' bit for bit
TEST(ContactLaws, OldPenaltyFormIsTheQuadraticLaw)
{
  std::vector<std::vector<double>> rows[2];
  const char *contacts[2] = {"contact penalty 1.0e10 2.0e-4",
                             "contact penalty quadratic 1.0e10 2.0e-4"};
  for (int v = 0; v < 2; v++) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, pdtest::projectile_plate(1.0e6) +
                 "fix p all pd/projectile 2.5e-3 0 0 0.00505 0 0 -100 density 7850 " + contacts[v] +
                 "\ntimestep 5.0e-8\nrun 0\n");
    for (int k = 0; k < 8; k++) {
      run(lmp, "run 10 pre no post no");
      std::vector<double> row;
      for (int n = 1; n <= 18; n++) row.push_back(evaluate(lmp, "f_p[" + std::to_string(n) + "]"));
      row.push_back(evaluate(lmp, "pe"));
      row.push_back(evaluate(lmp, "ke"));
      rows[v].push_back(row);
    }
    pdtest::close_lammps(lmp);
  }
  EXPECT_GT(rows[0].back()[9], 0.0) << "nodes in contact";
  EXPECT_GT(rows[0].back()[15], 0.0) << "penalty energy";
  EXPECT_EQ(rows[0], rows[1]);
}

// the penalty law goes into the projectile's restart record: the same command continues the
// run as if it had not stopped; another law is warned about
TEST(ContactLaws, PenaltyLawInTheProjectileRestart)
{
  const std::string file = "pdfrac_test_contact_penalty_restart.bin";
  const std::string fix = "fix p all pd/projectile 2.5e-3 0 0 0.00505 0 0 -100 density 7850 ";
  const std::string hertz = "contact penalty hertz 5.0e10 2.0e-4";
  const std::string setup = pdtest::projectile_plate(1.0e6) + fix + hertz + "\ntimestep 5.0e-8\n";
  LAMMPS *straight = pdtest::open_lammps();
  run(straight, setup + "run 80\n");
  LAMMPS *first = pdtest::open_lammps();
  run(first, setup + "run 40\nwrite_restart " + file + "\n");
  pdtest::close_lammps(first);
  const std::string logfile = "pdfrac_test_contact_penalty_restart.log";
  LAMMPS *second = pdtest::open_lammps_logged(logfile);
  run(second,
      "read_restart " + file + "\nfix nve all nve\n" + fix + hertz + "\ntimestep 5.0e-8\nrun 40\n");
  EXPECT_GT(evaluate(straight, "f_p[10]"), 0.0) << "nodes in contact";
  for (int n : {3, 6, 9, 16})
    EXPECT_EQ(evaluate(second, "f_p[" + std::to_string(n) + "]"),
              evaluate(straight, "f_p[" + std::to_string(n) + "]"))
        << "f_p[" << n << "]";
  run(second, "unfix p\n");
  pdtest::close_lammps(second);
  std::ifstream in(logfile);
  const std::string same((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(same.find("WARNING: Fix pd/projectile"), std::string::npos) << same;

  LAMMPS *other = pdtest::open_lammps_logged(logfile);
  run(other, "read_restart " + file + "\nfix nve all nve\n" + fix +
                 "contact penalty linear 1.0e7 2.0e-4\nrun 0\n");
  pdtest::close_lammps(other);
  std::ifstream in2(logfile);
  const std::string text((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("contact penalty linear 1e+07 0.0002 differs from the restart file's "
                      "penalty hertz 5e+10 0.0002"),
            std::string::npos)
      << text;
  pdtest::close_lammps(straight);
  std::remove(file.c_str());
  std::remove(logfile.c_str());
}

namespace {
// chunks of 50 steps: the largest |relative residual| and the largest ledger element after one
void run_in_chunks(LAMMPS *lmp, int chunks, int element, double &worst, double &largest)
{
  worst = largest = 0.0;
  for (int k = 0; k < chunks; k++) {
    run(lmp, "run 50 pre no post no");
    worst = std::max(worst, std::fabs(ledger(lmp, L_REL)));
    largest = std::max(largest, ledger(lmp, element));
  }
}
}    // namespace

// the ledger closes in contact runs with the Hertz law: two 2D plates collide (pd/bond's
// contact), and a sphere strikes a plate obliquely (the projectile's penalty shell)
TEST(ContactLaws, LedgerClosesWithHertzContact)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, pdtest::colliding_plates(" contact hertz 3.8e10") +
               "compute led all pd/energy/ledger\nthermo_style custom step pe ke c_led[13]\n"
               "run 0\n");
  double worst, cmax;
  run_in_chunks(lmp, 40, L_CONTACT, worst, cmax);
  const double vleft = evaluate(lmp, "vcm(left,x)");
  report(format("2D plates at +-20 m/s, Hertz contact: largest contact energy %.4g of %.4g J "
                "put in, max |residual| / energy in %.3g, left plate at %.4g m/s",
                cmax, ledger(lmp, L_EIN), worst, vleft));
  EXPECT_GT(cmax, 1e-3 * ledger(lmp, L_EIN)) << "the plates must touch";
  EXPECT_LT(vleft, 0.0) << "and rebound";
  EXPECT_LT(worst, 1e-4);
  pdtest::close_lammps(lmp);

  LAMMPS *impact = pdtest::open_lammps();
  run(impact, pdtest::projectile_plate(1.0e6) +
                  "fix p all pd/projectile 2.5e-3 -0.002 0 0.00552 15 0 -20 density 7850 "
                  "contact penalty hertz 2.0e11 2.0e-4\ncompute led all pd/energy/ledger\n"
                  "timestep 5.0e-8\nrun 0\n");
  double pworst, pmax;
  run_in_chunks(impact, 30, L_PPEN, pworst, pmax);
  report(format("oblique impact, Hertz penalty shell: largest penalty energy %.4g of %.4g J, "
                "max |residual| / energy in %.3g",
                pmax, ledger(impact, L_EIN), pworst));
  EXPECT_GT(pmax, 1e-3 * ledger(impact, L_EIN)) << "the shell must act";
  EXPECT_LT(pworst, 1e-3);
  pdtest::close_lammps(impact);
}

// pair_style pd/bond/omp calls the same contact loop on each thread's share of the pairs:
// with the Hertz law 2 threads follow 1 through the plates' collision
TEST(ContactLaws, HertzOnTwoThreadsFollowsOneThread)
{
  LAMMPS *one = pdtest::open_lammps();
  LAMMPS *two = pdtest::open_lammps();
  run(two, "package omp 2\nsuffix omp");
  for (LAMMPS *lmp : {one, two})
    run(lmp, pdtest::colliding_plates(" contact hertz 3.8e10") + "run 1200 post no\n");
  EXPECT_EQ(std::string(two->force->pair_style), "pd/bond/omp");
  EXPECT_LT(evaluate(one, "vcm(left,x)"), 19.0) << "the plates must be in contact";
  const double dx = pdtest::max_difference(pdtest::positions(one), pdtest::positions(two));
  const double df = pdtest::max_relative_difference(pdtest::forces(one), pdtest::forces(two));
  EXPECT_LT(dx, 1e-13);
  EXPECT_LT(df, 1e-9);
  pdtest::close_lammps(one);
  pdtest::close_lammps(two);
}
