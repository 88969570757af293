/* the Weibull critical stretch does not depend on the number of MPI ranks or threads: each
   bond's draw comes from its node IDs, so a pre-cracked plate pulled apart breaks the same
   bonds on 1 rank, on 2, and on 2 ranks with 2 threads each. The nodes come from a data
   file, so that their IDs are the same for every decomposition (create_atoms numbers them
   by rank). Run through mpirun -np 2. */

#include "lmp_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mpi.h>
#include <string>

using LAMMPS_NS::LAMMPS;

namespace {
const char *kDataFile = "pdfrac_test_weibull_ranks.data";
const int kNx = 80, kNy = 40;
const double kSpacing = 0.0005;

// a plate of kNx x kNy nodes, numbered row by row (rank 0 writes it)
void write_plate()
{
  FILE *fp = std::fopen(kDataFile, "w");
  ASSERT_NE(fp, nullptr);
  std::fprintf(fp, "plate of %d x %d nodes, numbered row by row\n\n%d atoms\n1 atom types\n\n", kNx,
               kNy, kNx * kNy);
  std::fprintf(fp, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # peri\n\n",
               kNx * kSpacing, kNy * kSpacing, -0.5 * kSpacing, 0.5 * kSpacing);
  int id = 1;
  for (int iy = 0; iy < kNy; iy++)
    for (int ix = 0; ix < kNx; ix++)
      std::fprintf(fp, "%d 1 2.5e-7 2440 %.17g %.17g 0\n", id++, (ix + 0.5) * kSpacing,
                   (iy + 0.5) * kSpacing);
  std::fclose(fp);
}

const char *kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
read_data pdfrac_test_weibull_ranks.data
pair_style pd/bond damage weibull k 4 scale 1.1 seed 1951
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.01 0.02 0.01
region top block INF INF 0.0195 INF INF INF units box
region bottom block INF INF INF 0.0005 INF INF units box
group top region top
group bottom region bottom
region edges block INF INF 0.0015 0.0185 INF INF side out units box
group edges region edges
fix keep edges pd/nofail
fix pull_top top addforce 0.0 1.4e10 0.0
fix pull_bottom bottom addforce 0.0 -1.4e10 0.0
fix nve all nve
timestep 5.0e-8
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
compute dmg all pd/damage/atom
compute bonds all pd/bonds
thermo_style custom step pe ke c_bonds[2]
thermo 50
run 400
)";

struct Result {
  double broken = 0.0, pe = 0.0;
  std::map<long, double> damage;    // by node ID
};

Result run_with(MPI_Comm comm, bool threads)
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  if (threads) pdtest::run(lmp, "package omp 2\nsuffix omp");
  pdtest::run(lmp, kPlate);
  r.broken = pdtest::compute_vector(lmp, "bonds", 2);
  r.pe = pdtest::evaluate(lmp, "pe");
  r.damage = pdtest::per_atom_compute(lmp, "dmg");
  pdtest::close_lammps(lmp);
  return r;
}

void expect_same(const Result &one, const Result &other, const char *what)
{
  EXPECT_EQ(one.broken, other.broken) << what;
  EXPECT_NEAR(one.pe, other.pe, 1e-10 * std::fabs(one.pe)) << what;
  ASSERT_EQ(one.damage.size(), other.damage.size());
  double worst = 0.0, most = 0.0;
  for (const auto &kv : one.damage) {
    worst = std::max(worst, std::fabs(kv.second - other.damage.at(kv.first)));
    most = std::max(most, kv.second);
  }
  EXPECT_LT(worst, 1e-12) << what << ": the damage of some node differs";
  EXPECT_GT(most, 0.3);
}
}    // namespace

TEST(WeibullRanks, OneRankTwoRanksAndThreadsBreakTheSameBonds)
{
  int size, rank;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  if (rank == 0) write_plate();
  MPI_Barrier(MPI_COMM_WORLD);
  Result one, two, threads;
  MPI_Comm solo = pdtest::rank0_alone();
  if (rank == 0) {
    one = run_with(solo, false);
    MPI_Comm_free(&solo);
  }
  two = run_with(MPI_COMM_WORLD, false);
  threads = run_with(MPI_COMM_WORLD, true);
  if (rank != 0) return;
  std::printf("Weibull law: broken bonds %.0f (1 rank), %.0f (2 ranks), %.0f (2 ranks x 2 "
              "threads)\n",
              one.broken, two.broken, threads.broken);
  EXPECT_GT(one.broken, 1000.0) << "the crack must have grown beyond the pre-crack";
  expect_same(one, two, "2 ranks");
  expect_same(one, threads, "2 ranks x 2 threads");
  std::remove(kDataFile);
}
