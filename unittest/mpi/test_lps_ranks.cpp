/* pair_style pd/lps on 1 and on 2 MPI ranks: a glass block pulled apart by a velocity ramp,
   with bonds breaking, gives the same broken bonds, energy and positions to round-off (the
   dilatation's sums and the weighted volumes cross the rank boundary).
   Run through mpirun -np 2. */

#include "lmp_fixture.h"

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
const char *kBlock = R"(
units si
atom_style peri
atom_modify map array
boundary s s s
lattice sc 0.001
region box block 0 16 0 8 0 6
create_box 1 box
create_atoms 1 box
set group all density 2440
set group all volume 1e-9
PAIR_LINES
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
fix nve all nve
run 0
timestep $(0.5*f_PD_FAMILY[3])
velocity all ramp vx -8 8 x 0 0.016 units box
thermo_style custom step pe ke f_PD_FAMILY[2]
run 150
)";

// positions keyed by the node's lattice site (create_atoms numbers the nodes by rank)
using Sites = std::map<std::vector<long>, std::vector<double>>;

struct Result {
  double broken = 0.0, pe = 0.0;
  Sites x;
};

// the pair lines of the run: pd/lps, or compat lps with alpha (peri/lps's node s0, whose
// running extremes cross the rank boundary)
std::string pair_lines = "pair_style pd/lps\npair_coeff 1 1 72e9 0.22 3.8 0.003";

Result run_on(MPI_Comm comm)
{
  LAMMPS *lmp = pdtest::open_lammps(comm);
  std::string script = kBlock;
  script.replace(script.find("PAIR_LINES"), 10, pair_lines);
  pdtest::run(lmp, script);
  Result r;
  r.broken = pdtest::evaluate(lmp, "f_PD_FAMILY[2]");
  r.pe = pdtest::evaluate(lmp, "pe");
  const auto x = pdtest::positions(lmp);
  for (const auto &kv : pdtest::reference_positions(lmp)) {
    std::vector<long> site;
    for (double c : kv.second) site.push_back(std::lround(c / 0.001));
    r.x[site] = x.at(kv.first);
  }
  pdtest::close_lammps(lmp);
  return r;
}
}    // namespace

void expect_ranks_agree()
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  Result one, two;
  if (!pdtest::on_one_and_all_ranks(run_on, one, two)) return;
  std::printf("pd/lps: broken bonds %.0f (1 rank) %.0f (2 ranks), pe %.10g / %.10g\n", one.broken,
              two.broken, one.pe, two.pe);
  EXPECT_GT(one.broken, 100.0) << "the block must break";
  EXPECT_EQ(one.broken, two.broken);
  EXPECT_NEAR(one.pe, two.pe, 1e-10 * std::fabs(one.pe));
  ASSERT_EQ(one.x.size(), two.x.size());
  double worst = 0.0;
  for (const auto &kv : one.x)
    for (int d = 0; d < 3; d++)
      worst = std::fmax(worst, std::fabs(kv.second[d] - two.x.at(kv.first)[d]));
  std::printf("pd/lps: max |x diff| %.3g m over %zu nodes\n", worst, one.x.size());
  EXPECT_LT(worst, 1e-13);    // metres, spacing 1e-3
}

TEST(LpsRanks, PulledBlockOnOneAndTwoRanksAgree)
{
  pair_lines = "pair_style pd/lps\npair_coeff 1 1 72e9 0.22 3.8 0.003";
  expect_ranks_agree();
}

TEST(LpsRanks, CompatLpsWithAlphaOnOneAndTwoRanksAgree)
{
  pair_lines = "pair_style pd/lps compat lps\npair_coeff 1 1 raw 43e9 29e9 0.003 2.0e-4 0.25";
  expect_ranks_agree();
}
