/* command pd/graded on 1 and on 2 MPI ranks: the same node set, atom ID for atom ID
   (positions, volumes, spacings, horizons, levels), after the nodes are sheared across the rank
   boundary (reneighbouring every step, atoms sorted) and after write_restart/read_restart;
   pair_style pd/bond on it, bonds breaking, the same by atom ID. Run through mpirun -np 2. */

#include "graded_plate.h"
#include "lmp_fixture.h"

#include "atom.h"
#include "fix_pd_family.h"
#include "modify.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <mpi.h>
#include <string>
#include <unistd.h>
#include <vector>

using LAMMPS_NS::FixPDFamily;
using LAMMPS_NS::LAMMPS;

namespace {

// every node's x, y, z, vfrac, mass, spacing, horizon and level, by atom ID
using NodeSet = std::map<long, std::vector<double>>;

NodeSet node_set(LAMMPS *lmp)
{
  NodeSet out = pdtest::positions(lmp);
  for (const char *name : {"vfrac", "mass", "d_pd_dx", "d_pd_delta", "i_pd_level"})
    for (const auto &kv : pdtest::property(lmp, name)) out[kv.first].push_back(kv.second);
  return out;
}

// how many of the local atoms of this rank are not in `before` (summed over ranks)
double arrivals(LAMMPS *lmp, const std::vector<long> &before)
{
  double mine = 0.0, all = 0.0;
  for (int i = 0; i < lmp->atom->nlocal; i++)
    if (std::find(before.begin(), before.end(), (long) lmp->atom->tag[i]) == before.end())
      mine += 1.0;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, lmp->world);
  return all;
}

struct Result {
  NodeSet created, drifted, restarted;
  double moved = 0.0;
  int ranks_with_nodes = 0;
};

Result run_on(MPI_Comm comm)
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, pdtest::kGradedPlate);
  r.created = node_set(lmp);
  int mine = lmp->atom->nlocal > 0, ranks = 0;
  MPI_Allreduce(&mine, &ranks, 1, MPI_INT, MPI_SUM, comm);
  r.ranks_with_nodes = ranks;
  std::vector<long> before(lmp->atom->tag, lmp->atom->tag + lmp->atom->nlocal);
  // a shear: the upper half 30 mm to the right, the lower half 30 mm to the left in 30 steps,
  // so that nodes cross the middle of the (shrink-wrapped) box, where the ranks meet
  pdtest::run(lmp, R"(
variable vx atom 2*(y>0)-1
velocity all set v_vx 0.0 0.0 units box
fix nve all nve
timestep 0.001
neighbor 0.001 bin
neigh_modify every 1 delay 0 check no
atom_modify sort 5 0.002
run 30
)");
  r.moved = arrivals(lmp, before);
  r.drifted = node_set(lmp);
  // the same restart file name on every rank of this run
  int pid = getpid();
  MPI_Bcast(&pid, 1, MPI_INT, 0, comm);
  const std::string file = "test_graded_ranks_" + std::to_string(pid) + ".restart";
  pdtest::run(lmp, "write_restart " + file + "\nclear\nread_restart " + file +
                       "\nfix PD_GRADED all property/atom d_pd_dx d_pd_delta i_pd_level ghost yes");
  r.restarted = node_set(lmp);
  MPI_Barrier(comm);
  int rank;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) std::remove(file.c_str());
  pdtest::close_lammps(lmp);
  return r;
}

}    // namespace

TEST(PDgradedRanks, SameNodeSetByAtomIdOnOneAndTwoRanks)
{
  Result one, two;
  if (!pdtest::on_one_and_all_ranks(run_on, one, two)) return;
  EXPECT_EQ(two.ranks_with_nodes, 2);
  EXPECT_EQ((long) one.created.size(), pdtest::kGradedPlateNodes);
  EXPECT_EQ(one.created, two.created);
  EXPECT_GT(two.moved, 100.0);
  EXPECT_EQ(one.drifted, two.drifted);
  EXPECT_EQ(two.restarted, two.drifted);
  EXPECT_EQ(one.restarted, two.restarted);
  // the drift moved every node and changed nothing else
  for (const auto &kv : two.drifted) {
    const auto &c = two.created.at(kv.first);
    EXPECT_NEAR(kv.second[0] - c[0], c[1] > 0 ? 0.03 : -0.03, 1e-12);
    for (size_t k = 1; k < c.size(); k++) EXPECT_EQ(kv.second[k], c[k]);
  }
  pdtest::report(pdtest::format("1 and 2 ranks: %g nodes, identical by atom ID; %g nodes changed "
                                "rank in the drift",
                                (double) two.created.size(), two.moved));
}

namespace {

// pd/bond on the graded plate (three levels around x = 10 mm), stretched along x until bonds
// break: the patch-test correction runs over both ranks (its sums in another order), the
// bonds of the rule cross the rank boundary
struct GradedRun {
  std::map<long, std::vector<double>> x;
  double broken = 0.0, lo = 0.0, hi = 0.0;
};

GradedRun pd_bond_on(MPI_Comm comm)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, std::string(pdtest::kGradedPlate) + R"(
pair_style pd/bond model plane/stress thickness 0.002
pair_coeff 1 1 72e9 3.8 0.0025
fix nve all nve
timestep 5e-8
run 0
variable vx atom 6.0*x/0.05
velocity all set v_vx NULL NULL
run 200
)");
  GradedRun r;
  r.x = pdtest::positions(lmp);
  r.broken = pdtest::evaluate(lmp, "f_PD_FAMILY[2]");
  pdtest::patch_factors(lmp, r.lo, r.hi);
  pdtest::close_lammps(lmp);
  return r;
}

}    // namespace

TEST(PDgradedRanks, PdBondOnAGradedSetIsTheSameOnOneAndTwoRanks)
{
  GradedRun one, two;
  if (!pdtest::on_one_and_all_ranks(pd_bond_on, one, two)) return;
  EXPECT_GT(one.broken, 100.0);
  EXPECT_EQ(one.broken, two.broken);
  EXPECT_LT(one.lo, 0.99);
  EXPECT_NEAR(one.lo, two.lo, 1e-9);
  EXPECT_NEAR(one.hi, two.hi, 1e-9);
  const double dx = pdtest::max_difference(one.x, two.x);
  EXPECT_LT(dx, 1e-13);
  pdtest::report(pdtest::format("pd/bond on the graded plate: %g bonds broken on 1 and 2 ranks, "
                                "positions within %.2g m, bond factors %.4g to %.4g",
                                one.broken, dx, one.lo, one.hi));
}
