/* The checks of the bond-family builder on 2 MPI ranks: every ERROR is decided on all ranks
   together (no hang, the same message on both, naming a node that only the other rank holds),
   and a horizon changed between runs rebuilds the same families as on 1 rank. The plate is
   split along x (processors 2 1 1): atoms with x > 10 mm are on rank 1.
   Run through mpirun -np 2. */

#include "lmp_fixture.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;
using pdtest::format;

namespace {

// 20 x 20 nodes of 1 mm, delta = 3 mm; atom k + 1 is at ((k % 20 + 0.5), (k / 20 + 0.5)) mm
const std::string kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
processors 2 1 1
lattice sq 0.001 origin 0.5 0.5 0.0
region plate block 0 0.02 0 0.02 -0.0005 0.0005 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440.0
set group all volume 1.0e-6
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
timestep 5.0e-8
)";

bool has(const std::string &text, const std::string &part)
{
  return text.find(part) != std::string::npos;
}

int nprocs()
{
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

// the ERROR of the commands on all ranks of MPI_COMM_WORLD; the same on every rank
std::string error_on_all(const std::string &commands)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg = error_of(lmp, commands);
  pdtest::close_lammps(lmp);
  // every rank got it (a rank without it would have hung in the collective before)
  int mine = msg.empty() ? 0 : 1, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  EXPECT_EQ(all, 1) << "an ERROR on some ranks only";
  return msg;
}

}    // namespace

TEST(FamilyGuardsRanks, TwoRanks)
{
  ASSERT_EQ(nprocs(), 2) << "run with mpirun -np 2";
}

// atom 400 is on rank 1: rank 0 names it and its z too
TEST(FamilyGuardsRanks, NodeOffThePlaneOnTheOtherRank)
{
  const std::string msg = error_on_all(kPlate + "set atom 400 z 1e-4\nrun 1");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 400 is at z = 0.0001 in a 2D simulation")) << msg;
}

TEST(FamilyGuardsRanks, DuplicateNodesOnOneRankStopBoth)
{
  // atom 396 (15.5 mm, 19.5 mm) is on rank 1
  const std::string msg =
      error_on_all(kPlate + "create_atoms 1 single 0.0155 0.0195 0.0 units box\n"
                            "set atom 401 volume 1.0e-6 density 2440.0\nrun 1");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atoms 396 and 401 are at the same position (0.0155, "
                       "0.0195, 0)"))
      << msg;
}

// atom 20 (19.5 mm, 0.5 mm) is on rank 1, its nearest node too; rank 0 names both
TEST(FamilyGuardsRanks, NodeVolumeOnTheOtherRank)
{
  const std::string msg = error_on_all(kPlate + "set atom 20 volume 1.0e-3\nrun 1");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 20 has volume 0.001, which implies a node spacing "
                       "of 0.0316228, more than its horizon 0.003, while its nearest node is "
                       "0.001 away"))
      << msg;
}

TEST(FamilyGuardsRanks, NoBondAtAll)
{
  const std::string msg = error_on_all(R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
processors 2 1 1
lattice sq 0.005 origin 0.5 0.5 0.0
region plate block 0 0.05 0 0.05 -0.0005 0.0005 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440.0 volume 1.0e-6
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
run 0
)");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: no node has a bond partner within its horizon")) << msg;
}

TEST(FamilyGuardsRanks, NeighborListAndBinsChecks)
{
  std::string msg = error_on_all(kPlate + "pair_coeff 1 1 72.0e9 3.8 0.05\n"
                                          "neigh_modify one 100 page 1000\nrun 0");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: a node has 399 nodes within the neighbor cutoff 0.05125"))
      << msg;
  msg = error_on_all(kPlate + "neighbor 2.0 bin\nrun 0");
  EXPECT_TRUE(has(msg, "The skin 2 is most of it")) << msg;
}

// the families rebuilt at a new horizon on 2 ranks are those of 1 rank, and those of a fresh
// build with the new horizon
TEST(FamilyGuardsRanks, HorizonChangedRebuildsAsOnOneRank)
{
  const std::string strain = "variable ux atom 5.0e-5*x\n"
                             "displace_atoms all move v_ux 0.0 0.0 units box\n";
  const std::string changed =
      "run 0\n" + strain + "run 2\npair_coeff 1 1 72.0e9 3.8 0.004\nrun 0\n";
  auto run_on = [&](MPI_Comm comm) {
    LAMMPS *lmp = pdtest::open_lammps(comm);
    std::string deck = kPlate;
    int n = 1;
    MPI_Comm_size(comm, &n);
    if (n == 1) deck.replace(deck.find("processors 2 1 1"), 16, "processors 1 1 1");
    const std::string msg = error_of(lmp, deck + changed);
    std::vector<double> r = {msg.empty() ? 1.0 : 0.0, evaluate(lmp, "f_PD_FAMILY[1]"),
                             evaluate(lmp, "pe"), evaluate(lmp, "f_PD_FAMILY[3]")};
    pdtest::close_lammps(lmp);
    return r;
  };
  std::vector<double> one, two;
  const bool root = pdtest::on_one_and_all_ranks(run_on, one, two);
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg =
      error_of(lmp, kPlate + "pair_coeff 1 1 72.0e9 3.8 0.004\nrun 0\n" + strain + "run 2");
  const double fresh_bonds = evaluate(lmp, "f_PD_FAMILY[1]");
  pdtest::close_lammps(lmp);
  EXPECT_EQ(msg, "");
  if (!root) return;
  ASSERT_EQ(one[0], 1.0);
  ASSERT_EQ(two[0], 1.0);
  pdtest::report(format("rebuilt at 4 mm: %.0f bonds on 1 rank, %.0f on 2 (fresh %.0f)", one[1],
                        two[1], fresh_bonds));
  EXPECT_EQ(two[1], one[1]);
  EXPECT_EQ(one[1], fresh_bonds);
  EXPECT_GT(one[2], 0.0);
  EXPECT_NEAR(two[2], one[2], 1.0e-12 * one[2]);
  EXPECT_NEAR(two[3], one[3], 1.0e-12 * one[3]);
}

// a pre-crack across the rank boundary cuts on both ranks: no warning; one off the body is
// said once
TEST(FamilyGuardsRanks, PrecrackCountsSummedOverRanks)
{
  const std::string log = "/tmp/pdfrac_test_family_ranks_precrack.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  const std::string msg =
      error_of(lmp, kPlate + "fix c all pd/precrack segment 0.005 0.01 0.015 0.01 segment 1 1 2 2\n"
                             "run 1");
  const double broken = evaluate(lmp, "f_PD_FAMILY[2]");
  pdtest::close_lammps(lmp);
  EXPECT_EQ(msg, "");
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;
  FILE *fp = fopen(log.c_str(), "r");
  ASSERT_NE(fp, nullptr);
  std::string text;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), fp)) > 0) text.append(buf, n);
  fclose(fp);
  std::remove(log.c_str());
  EXPECT_GT(broken, 0.0);
  EXPECT_FALSE(has(text, "segment 1 (0.005")) << text;
  EXPECT_TRUE(has(text, "WARNING: Fix pd/precrack: segment 2 (1 1 2 2) of fix c cuts no bond"))
      << text;
}
