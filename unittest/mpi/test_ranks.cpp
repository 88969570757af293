/* results do not depend on the number of MPI ranks: a short crack-growth run of a
   pre-cracked glass plate on 1 rank and on 2 ranks (domain split across the crack path)
   gives the same broken bonds and the same damage per node to round-off.
   Run through mpirun -np 2. */

#include "lmp_fixture.h"

#include "force.h"
#include "lammps.h"
#include "pair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mpi.h>

using LAMMPS_NS::LAMMPS;

namespace {
const char *kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 80 0 40 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.01 0.02 0.01
region top block INF INF 39 40 INF INF
region bottom block INF INF 0 1 INF INF
region edges block INF INF 3 37 INF INF side out
group top region top
group bottom region bottom
group edges region edges
fix keep edges pd/nofail
fix pull_top top addforce 0.0 1.6e10 0.0
fix pull_bottom bottom addforce 0.0 -1.6e10 0.0
fix nve all nve
timestep 5.0e-8
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
compute dmg all pd/damage/atom
compute bonds all pd/bonds
compute tips all pd/cracktip seed 0.02 0.01 window 1.0e-6
thermo_style custom step pe ke c_bonds[2] c_tips[*]
thermo 20
)";

// a plate as examples/crack-branching's (Ha and Bobaru's loads), smaller: the pre-crack and
// the crack run along its mirror line y = 0, between two node rows, and branch at ~14 us
const char *kMirrorPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.00025 origin 0.5 0.5 0.0
region plate block -0.02 0.02 -0.008 0.008 -0.000125 0.000125 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440
set group all volume 6.25e-8
pair_style pd/bond model plane/stress kernel constant volume hhb
pair_coeff 1 1 72.0e9 135.0 0.001
neighbor 0.00025 bin
fix crack all pd/precrack segment -0.02 0.0 0.0 0.0
region band_top block INF INF 0.007 INF INF INF units box
region band_bot block INF INF INF -0.007 INF INF units box
group band_top region band_top
group band_bot region band_bot
group nofail union band_top band_bot
fix safe nofail pd/nofail
region row_top block INF INF 0.00775 INF INF INF units box
region row_bot block INF INF INF -0.00775 INF INF units box
group row_top region row_top
group row_bot region row_bot
fix pull_top row_top addforce 0.0 4.8e10 0.0
fix pull_bot row_bot addforce 0.0 -4.8e10 0.0
fix nve all nve
timestep 4.5e-8
compute tips all pd/cracktip seed 0.0 0.0 threshold 0.35 window 1.0e-6
thermo_style custom step pe c_tips[*]
thermo 20
)";

// compute pd/cracktip's vector after each of `blocks` runs of `steps` steps
std::vector<double> tip_history(LAMMPS *lmp, int blocks, int steps)
{
  std::vector<double> tips;
  for (int block = 0; block < blocks; block++) {
    pdtest::run(lmp, pdtest::format("run %.0f", steps));
    for (int k = 1; k <= 10; k++)
      tips.push_back(pdtest::evaluate(lmp, pdtest::format("c_tips[%.0f]", k)));
  }
  return tips;
}

// atom IDs from create_atoms depend on the decomposition: nodes are matched by their
// reference position (on a 0.5 mm grid, so a 1 um key is exact)
typedef std::pair<long, long> NodeKey;

struct Result {
  double broken = 0.0, pe = 0.0;
  std::vector<double> tips;    // compute pd/cracktip's vector every 20 steps
  std::map<NodeKey, double> damage;
  std::map<NodeKey, std::vector<double>> x;
  double ghost_share = 0.0;    // threads: the largest over the ranks (pd/bond/omp)
};

Result run_with(MPI_Comm comm, bool threads)
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  if (threads) pdtest::run(lmp, "package omp 2\nsuffix omp");
  pdtest::run(lmp, kPlate);
  r.tips = tip_history(lmp, 20, 20);
  if (threads) {
    int dim = -1;
    const auto *share = (const double *) lmp->force->pair->extract("ghost_share", dim);
    double mine = share ? *share : -1.0;
    MPI_Allreduce(&mine, &r.ghost_share, 1, MPI_DOUBLE, MPI_MAX, comm);
  }
  r.broken = pdtest::compute_vector(lmp, "bonds", 2);
  r.pe = pdtest::evaluate(lmp, "pe");
  const auto x0 = pdtest::reference_positions(lmp);
  const auto damage = pdtest::per_atom_compute(lmp, "dmg");
  const auto x = pdtest::positions(lmp);
  for (const auto &kv : x0) {
    const NodeKey key(std::lround(kv.second[0] * 1e6), std::lround(kv.second[1] * 1e6));
    r.damage[key] = damage.at(kv.first);
    r.x[key] = x.at(kv.first);
  }
  pdtest::close_lammps(lmp);
  return r;
}

Result run_on(MPI_Comm comm)
{
  return run_with(comm, false);
}

// the largest difference of the nodes' positions and damage of two runs
void compare_nodes(const Result &one, const Result &two, double &worst_x, double &worst_damage,
                   double &max_damage)
{
  worst_damage = worst_x = max_damage = 0.0;
  ASSERT_EQ(one.damage.size(), two.damage.size());
  for (const auto &kv : one.damage) {
    worst_damage = std::max(worst_damage, std::fabs(kv.second - two.damage.at(kv.first)));
    max_damage = std::max(max_damage, kv.second);
    for (int d = 0; d < 2; d++)
      worst_x = std::max(worst_x, std::fabs(one.x.at(kv.first)[d] - two.x.at(kv.first)[d]));
  }
}
}    // namespace

TEST(Ranks, CrackGrowthOnOneAndTwoRanksAgree)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  Result one, two;
  if (!pdtest::on_one_and_all_ranks(run_on, one, two)) return;
  EXPECT_GT(two.broken, 1000.0) << "the crack must have grown beyond the pre-crack";
  EXPECT_EQ(one.broken, two.broken);
  // the crack tips every 20 steps: the same on any number of ranks (lengths to 1e-9 of the
  // 0.5 mm spacing, speeds to 1e-9 m/s)
  ASSERT_EQ(one.tips.size(), 200u);
  ASSERT_EQ(two.tips.size(), 200u);
  const double *last = two.tips.data() + two.tips.size() - 10;
  EXPECT_GE(last[0], 1.0) << "a crack tip must be found";
  int rows_with_a_tip = 0;
  for (size_t n = 0; n < one.tips.size(); n++) {
    EXPECT_NEAR(one.tips[n], two.tips[n], 5e-13 + 1e-12 * std::fabs(one.tips[n]))
        << "c_tips[" << n % 10 + 1 << "] after " << 20 * (n / 10 + 1) << " steps";
    if (n % 10 == 0 && one.tips[n] > 0.0) rows_with_a_tip++;
  }
  EXPECT_GE(rows_with_a_tip, 5);
  std::printf("crack tips: a tip in %d of 20 rows; at the end %.0f tip(s), length %.4g m, "
              "leading tip (%.5g, %.3g) m, speed %.4g m/s on 1 rank; the same on 2\n",
              rows_with_a_tip, last[0], last[1], last[2], last[3], last[4]);
  EXPECT_NEAR(one.pe, two.pe, 1e-10 * std::fabs(one.pe));
  double worst_damage = 0.0, worst_x = 0.0, max_damage = 0.0;
  compare_nodes(one, two, worst_x, worst_damage, max_damage);
  std::printf("broken bonds %.0f (1 rank) %.0f (2 ranks); max |damage diff| %.3g; "
              "max |x diff| %.3g m\n",
              one.broken, two.broken, worst_damage, worst_x);
  EXPECT_GT(max_damage, 0.3);
  EXPECT_LT(worst_damage, 1e-12);
  EXPECT_LT(worst_x, 1e-13);    // metres, spacing 5e-4
}

// two ranks with two threads each (4 threads on the 2 cores here): the bonds to the other
// rank's ghosts are on the first thread (of the rank that stores them: a bond is stored on
// the node it points away from); the same crack as one rank, one thread
TEST(Ranks, TwoRanksWithTwoThreadsEachFollowOneRank)
{
  int size, rank;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  Result one, two;
  MPI_Comm solo = pdtest::rank0_alone();
  if (rank == 0) {
    one = run_with(solo, false);
    MPI_Comm_free(&solo);
  }
  two = run_with(MPI_COMM_WORLD, true);
  if (rank != 0) return;
  std::printf("2 ranks x 2 threads: broken bonds %.0f (1 rank %.0f); first thread's share in "
              "bonds to ghosts %.2f\n",
              two.broken, one.broken, two.ghost_share);
  EXPECT_GT(two.ghost_share, 0.0) << "the bonds to ghosts must be on the first thread";
  EXPECT_GT(two.broken, 1000.0);
  EXPECT_EQ(one.broken, two.broken);
  EXPECT_NEAR(one.pe, two.pe, 1e-10 * std::fabs(one.pe));
  double worst_damage = 0.0, worst_x = 0.0, max_damage = 0.0;
  compare_nodes(one, two, worst_x, worst_damage, max_damage);
  EXPECT_GT(max_damage, 0.3);
  EXPECT_LT(worst_damage, 1e-12);
  EXPECT_LT(worst_x, 1e-13);
}

// mirror-image nodes differ by round-off, which differs with the number of ranks and
// threads: the tip between them, its speed and the leading branch must not depend on it
std::vector<double> mirror_tip_history(MPI_Comm comm, bool threads)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  if (threads) pdtest::run(lmp, "package omp 2\nsuffix omp");
  pdtest::run(lmp, kMirrorPlate);
  auto tips = tip_history(lmp, 20, 20);
  pdtest::close_lammps(lmp);
  return tips;
}

// rows of 10 values of compute pd/cracktip: lengths and positions to 1e-9 spacings, counts,
// speeds and times to 1e-9 (relative)
void expect_same_tips(const std::vector<double> &one, const std::vector<double> &other,
                      double spacing, const char *what)
{
  ASSERT_EQ(one.size(), other.size());
  for (size_t n = 0; n < one.size(); n++) {
    const int k = (int) (n % 10);
    const bool length = k == 1 || k == 2 || k == 3 || k == 7 || k == 8;
    EXPECT_NEAR(one[n], other[n], length ? 1e-9 * spacing : 1e-9 * std::fabs(one[n]) + 1e-15)
        << what << ": c_tips[" << k + 1 << "] after " << 20 * (n / 10 + 1) << " steps";
  }
}

TEST(Ranks, TipsOfACrackOnAMirrorLineAgree)
{
  int size, rank;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  std::vector<double> one, two, two_threaded;
  MPI_Comm solo = pdtest::rank0_alone();
  if (rank == 0) {
    one = mirror_tip_history(solo, false);
    MPI_Comm_free(&solo);
  }
  two = mirror_tip_history(MPI_COMM_WORLD, false);
  two_threaded = mirror_tip_history(MPI_COMM_WORLD, true);
  if (rank != 0) return;
  ASSERT_EQ(one.size(), 200u);
  const double spacing = 0.00025;
  expect_same_tips(one, two, spacing, "2 ranks");
  expect_same_tips(one, two_threaded, spacing, "2 ranks x 2 threads");
  int on_line = 0, branched = 0;
  for (size_t row = 0; row < 20; row++) {
    const double *a = one.data() + 10 * row;
    // the tip of the straight crack lies between the two mirror rows
    if (a[0] == 1.0 && a[2] > 0.0 && std::fabs(a[3]) < 1e-9 * spacing) on_line++;
    if (a[6] > 0.0) branched++;
  }
  std::printf("mirror plate: %d of 20 rows with the tip on the mirror line, %d after "
              "branching; at the end %.0f tips, leading tip (%.5g, %.5g) m at %.4g m/s on 1 "
              "rank, on 2 and on 2 x 2 threads\n",
              on_line, branched, one[190], one[192], one[193], one[194]);
  EXPECT_GE(on_line, 5) << "the crack must grow along the mirror line before it branches";
  EXPECT_GE(branched, 2) << "the crack must branch";
}

// f_PD_FAMILY[4], the sharp stable time step (Lanczos over all ranks' nodes, start vector
// from the node IDs): the same on 1 and 2 ranks on a 3D block with free faces and two
// materials of different densities and stiffnesses
TEST(Ranks, SharpTimestepIsTheSameOnOneAndTwoRanks)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  struct Steps {
    double sharp = 0.0, silling = 0.0;
  } one, two;
  // the second time the box is twice as long as the block: one of two ranks has no node
  bool empty_rank = false;
  auto run_block = [&empty_rank](MPI_Comm comm) {
    Steps s;
    LAMMPS *lmp = pdtest::open_lammps(comm);
    pdtest::run(lmp, std::string(empty_rank ? "boundary f s s\n" : "boundary s s s\n") + R"(
units si
dimension 3
atom_style peri
atom_modify map array
lattice sc 0.001 origin 0.5 0.5 0.5
region block block 0 14 0 10 0 6
region box block 0 28 0 10 0 6
create_box 2 box
create_atoms 1 region block
region half block 0 7 INF INF INF INF
set region half type 2
set group all volume 1.0e-9
set type 1 density 2440
set type 2 density 1200
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
pair_coeff 2 2 2.4e9 2000 0.003
neighbor 0.0005 bin
fix nve all nve
timestep 1.0e-9
run 0
)");
    s.sharp = pdtest::evaluate(lmp, "f_PD_FAMILY[4]");
    s.silling = pdtest::evaluate(lmp, "f_PD_FAMILY[3]");
    pdtest::close_lammps(lmp);
    return s;
  };
  Steps alone;
  const bool rank0 = pdtest::on_one_and_all_ranks(run_block, one, two);
  // (a hang here: a rank without nodes skipped the operator's communication)
  empty_rank = true;
  alone = run_block(MPI_COMM_WORLD);
  if (!rank0) return;
  std::printf("3D block of two materials: sharp step %.10g s on 1 rank, %.10g s on 2, "
              "%.10g s on 2 with one of them empty (%.4f times the Silling-Askari bound)\n",
              one.sharp, two.sharp, alone.sharp, one.sharp / one.silling);
  EXPECT_GT(one.sharp, 1.3 * one.silling);
  EXPECT_NEAR(one.sharp, two.sharp, 1.0e-7 * one.sharp);
  EXPECT_NEAR(one.sharp, alone.sharp, 1.0e-7 * one.sharp);
  EXPECT_NEAR(one.silling, two.silling, 1.0e-12 * one.silling);
}
