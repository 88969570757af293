/* pair_style pd/bond stencil yes against stencil no on the same input: a 3D block torn
   apart (bonds break, reneighbouring and atom sorting renumber the nodes, energy and
   pressure every few steps), two pre-cracked 2D plates colliding (contact), and a graded 2D
   plate (three lattices of three spacings); the same broken bonds, positions and energy to
   round-off, and the stencil must hold most bonds. And its ERRORs. */

#include "graded_plate.h"
#include "lmp_fixture.h"

#include "force.h"
#include "lammps.h"
#include "pair_pd_bond.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::run;

namespace {

// a 3D glass block pulled apart along x (bonds break in the middle), energy and pressure
// every 5 steps, reneighbouring and sorting every 10
std::string torn_block(const std::string &stencil)
{
  return "units si\nboundary s s s\natom_style peri\natom_modify map array sort 10 0.0\n"
         "lattice sc 0.0005\nregion box block 0 30 0 12 0 8\ncreate_box 1 box\n"
         "create_atoms 1 box\nset group all volume 1.25e-10\nset group all density 2440\n"
         "pair_style pd/bond stencil " +
         stencil +
         "\npair_coeff 1 1 72e9 3.8 0.0015\n"
         "variable vx atom 4.0*(x-0.0075)/0.0075+20.0*(x>0.0075)-20.0*(x<0.0075)\n"
         "velocity all set v_vx 0 0 units box\nfix 1 all nve\ntimestep 2.0e-8\n"
         "neighbor 0.0001 bin\nneigh_modify every 10 delay 0 check no\n"
         "compute bonds all pd/bonds\nthermo_style custom step pe press pxx pyy c_bonds[2]\n"
         "thermo 5\nrun 120 post no\n";
}

// two 2D glass plates with short pre-cracks colliding at 2 x 40 m/s (the contact of
// test_variants)
std::string collision(const std::string &stencil)
{
  return "units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map array\n"
         "lattice sq 0.001 origin 0.5 0.5 0\nregion box block -1 30 -1 11 -0.5 0.5\n"
         "create_box 1 box\nregion left block 0 14 0 10 -0.5 0.5\n"
         "region right block 15 29 0 10 -0.5 0.5\ncreate_atoms 1 region left\n"
         "create_atoms 1 region right\ngroup left region left\ngroup right region right\n"
         "set group all volume 1.0e-6\nset group all density 2440\n"
         "pair_style pd/bond contact hertz 3.8e10 stencil " +
         stencil +
         "\npair_coeff * * 72.0e9 3.8 0.003\n"
         "fix crack all pd/precrack segment 0.007 0.0 0.007 0.004 segment 0.022 0.006 0.022 0.010\n"
         "velocity left set 40 0 0 units box\nvelocity right set -40 0 0 units box\n"
         "fix nve all nve\ntimestep 1.0e-7\nneighbor 0.0005 bin\ncompute bonds all pd/bonds\n"
         "thermo_style custom step pe ke c_bonds[2]\nrun 200 post no\n";
}

// the graded plate of the pd/graded tests, struck at its fine zone
std::string graded(const std::string &stencil)
{
  return std::string(pdtest::kGradedPlate) + "pair_style pd/bond stencil " + stencil +
         "\npair_coeff 1 1 72e9 3.8 0.01\n"
         "variable vy atom 30.0*exp(-((x-0.01)^2+y^2)/2.5e-5)\n"
         "velocity all set 0 v_vy 0 units box\nfix 1 all nve\ntimestep 5.0e-8\n"
         "compute bonds all pd/bonds\nthermo_style custom step pe ke c_bonds[2]\nthermo 10\n"
         "run 150 post no\n";
}

// a periodic 3D block under a smooth displacement and a box stretch (the block of the
// peri/pmb comparisons), then 40 steps: the ghosts are periodic images of local nodes
std::string periodic_block(const std::string &stencil)
{
  return "units si\nboundary p p p\natom_style peri\natom_modify map array\n"
         "lattice sc 0.0005\nregion box block 0 12 0 10 0 10\ncreate_box 1 box\n"
         "create_atoms 1 box\nset group all volume 1.25e-10\nset group all density 2200\n"
         "pair_style pd/bond stencil " +
         stencil +
         "\npair_coeff 1 1 72e9 3.8 0.0015\nneighbor 0.0001 bin\ncompute bonds all pd/bonds\n"
         "thermo_style custom step pe press c_bonds[2]\nrun 0\n"
         "variable ux atom 0.00001*sin(2*PI*x/lx)+0.000003*cos(2*PI*y/ly)*sin(4*PI*z/lz)\n"
         "displace_atoms all move v_ux 0 0 units box\n"
         "change_box all x scale 1.004 y scale 1.0001 remap\n"
         "variable vx atom 5.0*sin(2*PI*y/ly)\nvelocity all set v_vx 0 0 units box\n"
         "fix 1 all nve\ntimestep 2.0e-8\nthermo 10\nrun 40 post no\n";
}

double stencil_share(LAMMPS *lmp)
{
  auto pair = dynamic_cast<LAMMPS_NS::PairPDBond *>(lmp->force->pair);
  if (!pair) return -1.0;
  return pair->stencil_bonds() / evaluate(lmp, "c_bonds[1]-c_bonds[2]");
}

// the same scene with and without the stencil: broken bonds, positions, energy
void expect_same_run(const std::string &with, const std::string &without, double min_share,
                     const char *what)
{
  LAMMPS *a = pdtest::open_lammps(), *b = pdtest::open_lammps();
  run(a, with);
  run(b, without);
  const double broken = evaluate(b, "c_bonds[2]");
  EXPECT_GT(broken, 0.0) << what << ": bonds must break";
  EXPECT_EQ(evaluate(a, "c_bonds[2]"), broken) << what;
  const double share = stencil_share(a);
  EXPECT_GT(share, min_share) << what << ": the stencil must hold the lattice's bonds";
  EXPECT_EQ(stencil_share(b), 0.0) << what;
  const auto xa = pdtest::positions(a), xb = pdtest::positions(b);
  EXPECT_LT(pdtest::max_difference(xa, xb), 1e-13) << what;
  EXPECT_LT(pdtest::max_relative_difference(pdtest::velocities(a), pdtest::velocities(b)), 1e-9)
      << what;
  const double pe = evaluate(b, "pe");
  EXPECT_NEAR(evaluate(a, "pe"), pe, 1e-9 * std::fabs(pe)) << what;
  pdtest::report(std::string(what) +
                 pdtest::format(": %g bonds broken, stencil share %.3f", broken, share));
  pdtest::close_lammps(a);
  pdtest::close_lammps(b);
}

}    // namespace

TEST(Stencil, TornBlockIsTheRowLoopsRun)
{
  expect_same_run(torn_block("yes"), torn_block("no"), 0.9, "torn 3D block");
  // pressure (the virial) on an energy step
  LAMMPS *a = pdtest::open_lammps(), *b = pdtest::open_lammps();
  run(a, torn_block("yes"));
  run(b, torn_block("no"));
  for (const char *v : {"pxx", "pyy"}) {
    const double p = evaluate(b, v);
    EXPECT_NEAR(evaluate(a, v), p, 1e-9 * std::fabs(p)) << v;
  }
  pdtest::close_lammps(a);
  pdtest::close_lammps(b);
}

// the torn block with the bonds read during the run (damage and family counts between
// reneighbourings, the second parts holding atom IDs then) and nodes deleted in its middle
// (fix evaporate: their bonds are removed from the rows and the stencil)
std::string torn_block_read_and_thinned(const std::string &stencil)
{
  std::string in = torn_block(stencil);
  const std::string tail = "thermo_style custom step pe press pxx pyy c_bonds[2]\nthermo 5\n";
  in.replace(in.find(tail), tail.size(),
             "compute dmg all pd/damage/atom\ncompute fam all pd/bonds/atom count family\n"
             "compute dsum all reduce sum c_dmg\ncompute fsum all reduce sum c_fam\n"
             "region middle block 14 16 0 12 0 8\n"
             "fix thin all evaporate 25 6 middle 4711\n"
             "thermo_style custom step pe c_dsum c_fsum c_bonds[2]\nthermo 7\n");
  return in;
}

TEST(Stencil, BondsReadAndNodesDeletedDuringARun)
{
  LAMMPS *a = pdtest::open_lammps(), *b = pdtest::open_lammps();
  run(a, torn_block_read_and_thinned("yes"));
  run(b, torn_block_read_and_thinned("no"));
  // 31 x 13 x 9 nodes, 6 deleted at steps 25, 50, 75 and 100
  EXPECT_EQ(evaluate(b, "count(all)"), 31.0 * 13.0 * 9.0 - 4.0 * 6.0) << "nodes must be deleted";
  EXPECT_EQ(evaluate(a, "count(all)"), evaluate(b, "count(all)"));
  EXPECT_EQ(evaluate(a, "c_bonds[1]"), evaluate(b, "c_bonds[1]"));
  EXPECT_EQ(evaluate(a, "c_bonds[2]"), evaluate(b, "c_bonds[2]"));
  for (const char *v : {"c_dsum", "c_fsum", "pe"}) {
    const double w = evaluate(b, v);
    EXPECT_NEAR(evaluate(a, v), w, 1e-9 * std::fabs(w)) << v;
  }
  EXPECT_GT(stencil_share(a), 0.9);
  EXPECT_LT(pdtest::max_difference(pdtest::positions(a), pdtest::positions(b)), 1e-13);
  pdtest::close_lammps(a);
  pdtest::close_lammps(b);
}

TEST(Stencil, PeriodicBlockIsTheRowLoopsRun)
{
  // (the box stretch moves the periodic images off the lattice of the reference positions:
  // the bonds to images across the boundary stay in the rows)
  expect_same_run(periodic_block("yes"), periodic_block("no"), 0.75, "periodic 3D block");
}

TEST(Stencil, CollidingPlatesAreTheRowLoopsRun)
{
  expect_same_run(collision("yes"), collision("no"), 0.5, "colliding 2D plates");
}

TEST(Stencil, GradedPlateIsTheRowLoopsRun)
{
  expect_same_run(graded("yes"), graded("no"), 0.5, "graded 2D plate");
}

TEST(Stencil, RunWithTheLedgerSaysTheStencilIsOff)
{
  const std::string log = "stencil_ledger.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  std::string in = torn_block("yes");
  in.replace(in.find("compute bonds"), 0, "compute led all pd/energy/ledger\n");
  in.replace(in.find("c_bonds[2]\n"), 0, "c_led[13] ");
  run(lmp, in);
  pdtest::close_lammps(lmp);
  std::ifstream f(log);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("pd/bond: stencil yes: every bond in the row loop this run: compute "
                      "pd/energy/ledger records every broken bond"),
            std::string::npos);
  std::remove(log.c_str());
}

TEST(Stencil, ErrorsNameTheKeyword)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string box = "units si\natom_style peri\nregion box block 0 1 0 1 0 1\n"
                          "create_box 1 box\n";
  EXPECT_NE(pdtest::error_of(lmp, box + "pair_style pd/bond stencil maybe\n")
                .find("stencil 'maybe', expected yes or no"),
            std::string::npos);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  EXPECT_NE(pdtest::error_of(lmp, box + "pair_style pd/bond compat pmb stencil yes\n")
                .find("stencil yes is for Silling's critical stretch, not compat pmb"),
            std::string::npos);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  EXPECT_NE(pdtest::error_of(lmp, box + "pair_style pd/bond damage raised 2.0 0.3 stencil yes\n")
                .find("stencil yes is for Silling's critical stretch (damage critical), not "
                      "damage raised"),
            std::string::npos);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  EXPECT_NE(pdtest::error_of(lmp, box + "pair_style pd/bond storage bond stencil yes\n")
                .find("stencil yes reads the bonds' table"),
            std::string::npos);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  run(lmp, "package omp 1\nsuffix omp");
  EXPECT_NE(pdtest::error_of(lmp, box + "pair_style pd/bond stencil yes\n")
                .find("pd/bond/omp: stencil yes is not available with threads"),
            std::string::npos);
  pdtest::close_lammps(lmp);
}
