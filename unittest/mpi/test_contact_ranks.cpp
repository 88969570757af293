/* node-node contact (compat pmb's short-range forces) does not depend on the number of MPI
   ranks: a block squeezed along x, periodic in y, split across the squeeze on 2 ranks, so
   that contact pairs join owned nodes and ghosts of another rank and periodic images. Each
   pair is kept on one rank (where its smaller atom ID is owned) and its force is sent back:
   the positions after the run agree with the 1-rank run to round-off.
   Run through mpirun -np 2. */

#include "lmp_fixture.h"
#include "squeezed_block.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mpi.h>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {
typedef std::map<std::vector<long>, std::vector<double>> ByPlace;

// atom IDs from create_atoms depend on the decomposition: nodes are matched by their
// reference position (on the 0.5 mm grid, a 1 um key is exact)
ByPlace run_block(MPI_Comm comm, const std::string &contact)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, pdtest::squeezed_block_nodes("s p s", "processors * 1 1\n") +
                       "pair_style pd/bond compat pmb" + contact +
                       "\npair_coeff * * raw 1.6863e22 0.0015001 0.5" +
                       pdtest::squeezed_block_run());
  const auto x0 = pdtest::reference_positions(lmp);
  const auto x = pdtest::positions(lmp);
  ByPlace out;
  for (const auto &kv : x0) {
    std::vector<long> key;
    for (double c : kv.second) key.push_back(std::lround(c * 1e6));
    out[key] = x.at(kv.first);
  }
  pdtest::close_lammps(lmp);
  return out;
}

// y is periodic (period 8 spacings): a node on the boundary may be wrapped in one run only
double max_difference(const ByPlace &a, const ByPlace &b)
{
  const double period[3] = {0.0, 0.004, 0.0};
  double worst = 0.0;
  for (const auto &kv : a)
    for (int d = 0; d < 3; d++) {
      double diff = kv.second[d] - b.at(kv.first)[d];
      if (period[d] > 0.0) diff = std::remainder(diff, period[d]);
      worst = std::max(worst, std::fabs(diff));
    }
  return worst;
}
}    // namespace

TEST(ContactRanks, SqueezedBlockOnOneAndTwoRanksAgree)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  ByPlace one, two;
  const auto with_contact = [](MPI_Comm comm) { return run_block(comm, ""); };
  const bool root = pdtest::on_one_and_all_ranks(with_contact, one, two);
  // the same run without contact on rank 0: the contact forces must matter in this run
  MPI_Comm solo = pdtest::rank0_alone();
  if (!root) return;
  const ByPlace none = run_block(solo, " contact none");
  MPI_Comm_free(&solo);
  ASSERT_EQ(one.size(), two.size());
  const double dranks = max_difference(one, two), dnone = max_difference(one, none);
  std::printf("squeezed block, 400 steps: |x(1 rank) - x(2 ranks)| = %.3g m; without contact "
              "the positions differ by %.3g m\n",
              dranks, dnone);
  EXPECT_GT(dnone, 1e-9) << "contact must be engaged in this run";
  EXPECT_LT(dranks, 1e-13);    // metres, spacing 5e-4
}
