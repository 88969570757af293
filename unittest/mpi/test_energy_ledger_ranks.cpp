/* compute pd/energy/ledger gives the same ledger on any number of ranks: a pre-cracked glass
   plate pulled by fix addforce (bonds break, external work) and an oblique penalty-shell impact
   of fix pd/projectile on a 3D plate (the penalty forces on nodes of both ranks), and a bar
   stretched by two fix move grips while it flies across the ranks' boundary, each on 1 rank
   and on 2 ranks, give all elements to round-off. Run through mpirun -np 2. */

#include "lmp_fixture.h"
#include "projectile_scene.h"

#include "compute.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {

constexpr int kElements = 16;

// the 2D plate of test_ranks.cpp (pre-crack, nofail edges, pulled rows), at 0.5 of the bound
const char *kCrackPlate = R"(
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
compute led all pd/energy/ledger
thermo_style custom step pe ke c_led[11]
thermo 50
)";

// the ledger after each of `blocks` runs of `steps`
std::vector<double> history(LAMMPS *lmp, int blocks, int steps)
{
  std::vector<double> out;
  const int icompute = lmp->modify->find_compute("led");
  for (int b = 0; b < blocks; b++) {
    pdtest::run(lmp, "run " + std::to_string(steps));
    auto c = lmp->modify->compute[icompute];
    c->compute_vector();
    out.insert(out.end(), c->vector, c->vector + kElements);
  }
  return out;
}

std::vector<double> crack_on(MPI_Comm comm)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, kCrackPlate);
  auto h = history(lmp, 8, 50);
  h.push_back(pdtest::evaluate(lmp, "f_PD_FAMILY[2]"));
  pdtest::close_lammps(lmp);
  return h;
}

std::vector<double> impact_on(MPI_Comm comm)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, pdtest::projectile_plate(1.0e6) +
                       "fix p all pd/projectile 0.0025 -0.0005 0.0003 0.00552 15.0 3.0 -20.0 "
                       "density 7850 contact penalty 3.0e10 2.0e-4\n"
                       "compute led all pd/energy/ledger\ntimestep 5.0e-8\n");
  auto h = history(lmp, 10, 50);
  pdtest::close_lammps(lmp);
  return h;
}

// a bar flying through a periodic box (across the ranks' boundary and the box's) held by
// two fix move grips that stretch it: the moved nodes' state migrates with them
std::vector<double> grips_on(MPI_Comm comm)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, R"(
units si
dimension 2
boundary p s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region box block 0 80 0 8 -0.5 0.5
create_box 1 box
region bar block 30 70 0 8 -0.5 0.5
create_atoms 1 region bar
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
region left block 30 33 INF INF INF INF
region right block 67 70 INF INF INF INF
group left region left
group right region right
group grips union left right
group body subtract all grips
velocity body set 100 0 0 units box
fix nve body nve
compute led all pd/energy/ledger
timestep 1.0e-7
fix hold left move linear 100 0 0 units box
fix pull right move linear 100.5 0.1 0 units box
)");
  auto h = history(lmp, 10, 200);
  pdtest::close_lammps(lmp);
  return h;
}

// every element of every row within round-off of the row's scale (its energy put in)
void expect_same(const std::vector<double> &one, const std::vector<double> &two, double tol)
{
  ASSERT_EQ(one.size(), two.size());
  double worst = 0.0;
  for (size_t row = 0; row + kElements <= one.size(); row += kElements) {
    const double scale = std::max(std::fabs(one[row + 11]), 1e-300);    // element 12
    for (int k = 0; k < kElements; k++) {
      // the relative residual (13) is measured on its own scale, 1
      const double s = k == 12 ? 1.0 : scale;
      const double d = std::fabs(one[row + k] - two[row + k]) / s;
      worst = std::max(worst, d);
      EXPECT_LT(d, tol) << "element " << k + 1 << " of row " << row / kElements << ": "
                        << one[row + k] << " vs " << two[row + k];
    }
  }
  std::printf("largest difference of the ledgers, relative to the energy put in: %.3g\n", worst);
}

}    // namespace

TEST(LedgerRanks, CrackRunWithExternalWorkOnOneAndTwoRanksAgree)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  std::vector<double> one, two;
  if (!pdtest::on_one_and_all_ranks(crack_on, one, two)) return;
  EXPECT_EQ(one.back(), two.back()) << "broken bonds";
  one.pop_back();
  two.pop_back();
  const double *last = two.data() + two.size() - kElements;
  EXPECT_GT(last[3], 0.0) << "bonds broke";
  EXPECT_GT(last[5], 0.0) << "fix addforce worked";
  std::printf("crack run: broken bonds' energy %.5g J, external work %.5g J, residual %.3g of "
              "the energy in\n",
              last[3], last[5], last[12]);
  expect_same(one, two, 1e-10);
}

TEST(LedgerRanks, FixMoveGripsAcrossRanksAgree)
{
  std::vector<double> one, two;
  if (!pdtest::on_one_and_all_ranks(grips_on, one, two)) return;
  const double *last = two.data() + two.size() - kElements;
  EXPECT_GT(last[15], 0.0) << "the grips gave energy";
  EXPECT_LT(std::fabs(last[12]), 1e-3);
  std::printf("grips: gave %.5g J, residual %.3g of the energy in\n", last[15], last[12]);
  expect_same(one, two, 1e-10);
}

TEST(LedgerRanks, PenaltyImpactOnOneAndTwoRanksAgree)
{
  std::vector<double> one, two;
  if (!pdtest::on_one_and_all_ranks(impact_on, one, two)) return;
  const double *last = two.data() + two.size() - kElements;
  EXPECT_GT(last[8], 0.0) << "the projectile gave the target energy";
  std::printf("impact: given to the target %.5g J, residual %.3g of the energy in\n", last[8],
              last[12]);
  expect_same(one, two, 1e-10);
}
