/* lamina types do not depend on the number of MPI ranks: a notched lamina plate with fiber
   bonds at 25 degrees, a region at another angle (fix pd/fiber) and the surface
   correction (per-node scaling factors of both bond kinds), pulled until bonds break, on 1
   rank and on 2 gives the same broken bonds, energies and split damage per node.
   Run through mpirun -np 2. */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <mpi.h>

using LAMMPS_NS::LAMMPS;

namespace {
const char *kLamina = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 60 0 30 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 1800
region ply block 40 INF INF INF INF INF
group ply region ply
fix f60 ply pd/fiber angle 60
pair_style pd/bond surface energy
pair_coeff 1 1 lamina 38.6e9 8.27e9 200 4.0e4 0.0015 angle 25
fix notch all pd/precrack segment 0.015 0.0045 0.015 0.0105
region left block INF 1 INF INF INF INF
region right block 59 INF INF INF INF INF
group left region left
group right region right
fix pull_l left addforce -8.0e10 0.0 0.0
fix pull_r right addforce 8.0e10 0.0 0.0
fix nve all nve
timestep 2.0e-8
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
compute dmf all pd/damage/atom bonds fiber
compute dmm all pd/damage/atom bonds matrix
compute bonds all pd/bonds
thermo_style custom step pe ke c_bonds[2]
thermo 50
run 300
)";

typedef std::pair<long, long> NodeKey;

struct Result {
  double broken = 0.0, pe = 0.0;
  std::map<NodeKey, double> fiber, matrix;
};

Result run_on(MPI_Comm comm)
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, kLamina);
  r.broken = pdtest::compute_vector(lmp, "bonds", 2);
  r.pe = pdtest::evaluate(lmp, "pe");
  const auto x0 = pdtest::reference_positions(lmp);
  const auto df = pdtest::per_atom_compute(lmp, "dmf");
  const auto dm = pdtest::per_atom_compute(lmp, "dmm");
  for (const auto &kv : x0) {
    const NodeKey key(std::lround(kv.second[0] * 1e6), std::lround(kv.second[1] * 1e6));
    r.fiber[key] = df.at(kv.first);
    r.matrix[key] = dm.at(kv.first);
  }
  pdtest::close_lammps(lmp);
  return r;
}
}    // namespace

TEST(LaminaRanks, NotchedPlateOnOneAndTwoRanksAgree)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  Result one, two;
  if (!pdtest::on_one_and_all_ranks(run_on, one, two)) return;
  EXPECT_GT(two.broken, 210.0 + 300.0) << "bonds must break beyond the 210 the notch cuts";
  EXPECT_EQ(one.broken, two.broken);
  EXPECT_NEAR(one.pe, two.pe, 1e-10 * std::fabs(one.pe));
  ASSERT_EQ(one.fiber.size(), two.fiber.size());
  double worst = 0.0, most_matrix = 0.0;
  for (const auto &kv : one.fiber) {
    worst = std::max(worst, std::fabs(kv.second - two.fiber.at(kv.first)));
    worst = std::max(worst, std::fabs(one.matrix.at(kv.first) - two.matrix.at(kv.first)));
    most_matrix = std::max(most_matrix, one.matrix.at(kv.first));
  }
  std::printf("lamina: broken %.0f (1 rank) %.0f (2 ranks), max |damage diff| %.3g\n", one.broken,
              two.broken, worst);
  EXPECT_GT(most_matrix, 0.3);
  EXPECT_LT(worst, 1e-12);
}
