/* pair_style pd/bond stencil yes on 1 and on 2 MPI ranks: a 3D block torn apart along x,
   split across the tear on 2 ranks, nodes migrating between the ranks (their rows leave
   the stencils), reneighbouring and sorting every 10 steps: the same broken bonds and
   positions to round-off, and on 2 ranks the same as the row loop alone; a restart
   continues the run as if it had not stopped. Run through mpirun -np 2. */

#include "lmp_fixture.h"

#include "atom.h"
#include "force.h"
#include "lammps.h"
#include "pair_pd_bond.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mpi.h>
#include <vector>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::run;

namespace {

std::string block(const std::string &stencil)
{
  return "units si\nboundary s s s\natom_style peri\natom_modify map array sort 10 0.0\n"
         "processors * 1 1\nlattice sc 0.0005\nregion box block 0 30 0 12 0 8\ncreate_box 1 box\n"
         "create_atoms 1 box\nset group all volume 1.25e-10\nset group all density 2440\n"
         "pair_style pd/bond stencil " +
         stencil +
         "\npair_coeff 1 1 72e9 3.8 0.0015\n"
         "variable vx atom 4.0*(x-0.0075)/0.0075+20.0*(x>0.0075)-20.0*(x<0.0075)\n"
         "variable vy atom 30.0*(x-0.0075)/0.015\n"
         "velocity all set v_vx v_vy 0 units box\nfix 1 all nve\ntimestep 2.0e-8\n"
         "neighbor 0.0001 bin\nneigh_modify every 10 delay 0 check no\n"
         "compute bonds all pd/bonds\nthermo_style custom step pe press c_bonds[2]\n"
         "thermo 5\n";
}

// atom IDs from create_atoms depend on the decomposition: nodes are matched by their
// reference position (on the 0.5 mm grid, a 1 um key is exact)
using ByPlace = std::map<long, std::vector<double>>;
ByPlace by_place(LAMMPS *lmp)
{
  const auto x0 = pdtest::reference_positions(lmp);
  const auto x = pdtest::positions(lmp);
  ByPlace out;
  for (const auto &kv : x0) {
    long key = 0;
    for (double c : kv.second) key = key * 100000 + std::lround(c * 1e6);
    out[key] = x.at(kv.first);
  }
  return out;
}

struct Result {
  ByPlace x;
  double broken = 0.0, pe = 0.0, held = 0.0;
};

Result run_on(MPI_Comm comm, const std::string &stencil, int steps)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  run(lmp, block(stencil) + "run " + std::to_string(steps) + " post no\n");
  Result r;
  r.x = by_place(lmp);
  r.broken = evaluate(lmp, "c_bonds[2]");
  r.pe = evaluate(lmp, "pe");
  double mine = static_cast<LAMMPS_NS::PairPDBond *>(lmp->force->pair)->stencil_bonds();
  MPI_Allreduce(&mine, &r.held, 1, MPI_DOUBLE, MPI_SUM, comm);
  pdtest::close_lammps(lmp);
  return r;
}

}    // namespace

TEST(StencilRanks, SameRunOnOneAndTwoRanksAndAsTheRowLoop)
{
  Result one, two;
  if (!pdtest::on_one_and_all_ranks([](MPI_Comm c) { return run_on(c, "yes", 150); }, one, two)) {
    run_on(MPI_COMM_WORLD, "no", 150);
    return;
  }
  const Result rows = run_on(MPI_COMM_WORLD, "no", 150);
  EXPECT_GT(one.broken, 1000.0);
  EXPECT_EQ(two.broken, one.broken);
  EXPECT_EQ(rows.broken, one.broken);
  EXPECT_LT(pdtest::max_difference(one.x, two.x), 1e-13);
  EXPECT_LT(pdtest::max_difference(rows.x, two.x), 1e-13);
  EXPECT_NEAR(two.pe, one.pe, 1e-9 * std::fabs(one.pe));
  // nodes that migrated keep their bonds in the rows: the stencils hold fewer on 2 ranks
  EXPECT_GT(two.held, 0.8 * one.held);
  EXPECT_LE(two.held, one.held);
  pdtest::report(pdtest::format("stencil on 1 / 2 ranks: %g / %g bonds held, %g broken", one.held,
                                two.held, one.broken));
}

TEST(StencilRanks, RestartContinuesTheRun)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string file = "stencil_ranks.restart";
  LAMMPS *whole = pdtest::open_lammps();
  run(whole, block("yes") + "run 120 post no\n");
  LAMMPS *first = pdtest::open_lammps();
  run(first, block("yes") + "run 60 post no\nwrite_restart " + file + "\n");
  pdtest::close_lammps(first);
  LAMMPS *second = pdtest::open_lammps();
  run(second, "read_restart " + file +
                  "\nfix 1 all nve\ntimestep 2.0e-8\nneighbor 0.0001 bin\n"
                  "neigh_modify every 10 delay 0 check no\ncompute bonds all pd/bonds\n"
                  "run 60 post no\n");
  const double held = static_cast<LAMMPS_NS::PairPDBond *>(second->force->pair)->stencil_bonds();
  double held_all = 0.0;
  MPI_Allreduce(&held, &held_all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_GT(held_all, 0.0) << "read_restart keeps stencil yes";
  EXPECT_EQ(evaluate(second, "f_PD_FAMILY[2]"), evaluate(whole, "f_PD_FAMILY[2]"));
  EXPECT_LT(pdtest::max_difference(pdtest::positions(second), pdtest::positions(whole)), 1e-13);
  pdtest::close_lammps(whole);
  pdtest::close_lammps(second);
  if (rank == 0) std::remove(file.c_str());
}
