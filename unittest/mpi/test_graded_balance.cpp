/* load balance of a graded node set by its bonds (compute pd/bonds/atom as the weight): a
   pre-cracked glass plate of pd/graded whose fine zones lie in its left half puts most of the
   bonds on the left ranks of the plain brick split. The balance command between runs (brick
   shift, and rcb with comm_style tiled) and fix balance during a run, weighted by each node's
   stored intact bonds, must bring the bonds per rank to within 1 % (the balance command) or
   10 % (fix balance, threshold 1.02, between rebalancings) of their mean, and the
   run must give what the same input gives on 1 rank: the same broken bonds, damage per node
   to round-off, positions to 1e-13 m. The families are built without the patch-test
   correction (patch no), whose iterations end at a tolerance that the number of ranks moves
   (damage on 1 and 2 ranks differs by about 1e-11 already at the build); one case keeps it
   and compares the damage to 1e-10. Run through mpirun -np 2 (ctest also runs it on 3). */

#include "lmp_fixture.h"

#include "atom.h"
#include "fix_pd_family.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mpi.h>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {

// 100 mm x 40 mm of 2 mm cells; cells of 1 mm in [-50, 0] x [-10, 10] mm and of 0.5 mm in
// [-50, -10] x [-5, 5] mm (750 + 600 + 1600 = 2950 nodes, m = 4), a 20 mm pre-crack from the
// left edge along y = 0, the top and bottom rows moved apart at 0.12 m/s each, no-fail
// strips along them; pair_style pd/bond patch no (see above). compute cost is the weight; fix keep
// holds it every 100 steps for the balance command of 29 Sep 2021 (whose variables refuse a compute
// between runs)
const char *kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
region box block -0.05 0.05 -0.02 0.02 -0.001 0.001 units box
create_box 1 box
pd/graded 1 0.002 m 4 density 2440 region box zone 1 -0.05 0.0 -0.01 0.01 zone 2 -0.05 -0.01 -0.005 0.005
pair_style pd/bond patch no
pair_coeff * * 72.0e9 3.8 0.008
fix crack all pd/precrack segment -0.05 0.0 -0.03 0.0
region top block INF INF 0.018 INF INF INF units box
region bottom block INF INF INF -0.018 INF INF units box
region edges block INF INF -0.015 0.015 INF INF side out units box
group top region top
group bottom region bottom
group edges region edges
fix keep_edges edges pd/nofail
fix nve all nve
fix hold_top top setforce 0.0 0.0 0.0
fix hold_bottom bottom setforce 0.0 0.0 0.0
velocity all ramp vy -0.12 0.12 y -0.02 0.02 units box
timestep 5.0e-8
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
compute dmg all pd/damage/atom
compute bonds all pd/bonds
compute cost all pd/bonds/atom
variable w atom 1+c_cost
fix keep all store/state 100 c_cost
variable wkeep atom 1+f_keep
thermo_style custom step pe ke c_bonds[1] c_bonds[2]
thermo 100
)";
const long kNodes = 2950;

// the plate, with the patch-test correction of pd/bond's default if patch
std::string plate(bool patch)
{
  std::string s = kPlate;
  if (patch) {
    const std::string no = "pair_style pd/bond patch no";
    s.replace(s.find(no), no.size(), "pair_style pd/bond");
  }
  return s;
}

int nprocs_of(LAMMPS *lmp)
{
  int n;
  MPI_Comm_size(lmp->world, &n);
  return n;
}

LAMMPS_NS::FixPDFamily *family_of(LAMMPS *lmp)
{
  return LAMMPS_NS::FixPDFamily::find(lmp->modify);
}

// the stored intact bonds of each rank's nodes (what its bond loops visit): largest over the
// mean, read from the rows themselves
double bond_imbalance(LAMMPS *lmp)
{
  auto family = family_of(lmp);
  double mine = 0.0;
  for (int i = 0; i < lmp->atom->nlocal; i++) mine += family->nbond[i];
  double max = 0.0, sum = 0.0;
  MPI_Allreduce(&mine, &max, 1, MPI_DOUBLE, MPI_MAX, lmp->world);
  MPI_Allreduce(&mine, &sum, 1, MPI_DOUBLE, MPI_SUM, lmp->world);
  return sum > 0.0 ? max * nprocs_of(lmp) / sum : 0.0;
}

double atom_imbalance(LAMMPS *lmp)
{
  double mine = lmp->atom->nlocal, max = 0.0, sum = 0.0;
  MPI_Allreduce(&mine, &max, 1, MPI_DOUBLE, MPI_MAX, lmp->world);
  MPI_Allreduce(&mine, &sum, 1, MPI_DOUBLE, MPI_SUM, lmp->world);
  return max * nprocs_of(lmp) / sum;
}

struct Stage {
  std::string what;
  double bonds = 0.0, atoms = 0.0;    // imbalance factors (max / mean over ranks)
};

struct Result {
  double broken = 0.0, broken_before = 0.0, pe = 0.0;
  std::map<long, double> damage;
  std::map<long, std::vector<double>> x;
  std::vector<Stage> stages;    // imbalance after each balancing step
  double cost_sum = 0.0, intact = 0.0;
};

void stage(LAMMPS *lmp, Result &r, const std::string &what)
{
  r.stages.push_back({what, bond_imbalance(lmp), atom_imbalance(lmp)});
}

void collect(LAMMPS *lmp, Result &r)
{
  r.broken = pdtest::compute_vector(lmp, "bonds", 2);
  r.intact = pdtest::compute_vector(lmp, "bonds", 1) - r.broken;
  r.pe = pdtest::evaluate(lmp, "pe");
  r.damage = pdtest::per_atom_compute(lmp, "dmg");
  r.x = pdtest::positions(lmp);
  for (const auto &kv : pdtest::per_atom_compute(lmp, "cost")) r.cost_sum += kv.second;
}

// 300 steps of crack growth on the brick split, the balance command by atom count and then
// by bonds (the weight held by fix keep at step 300), 300 more steps
Result run_balance_command(MPI_Comm comm, const std::string &comm_style, const std::string &balance)
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, comm_style + "\n" + plate(false) + "run 300\n");
  r.broken_before = pdtest::compute_vector(lmp, "bonds", 2);
  stage(lmp, r, "brick");
  pdtest::run(lmp, balance);
  stage(lmp, r, "atoms");
  pdtest::run(lmp, balance + " weight var wkeep");
  stage(lmp, r, "bonds");
  pdtest::run(lmp, "run 300");
  collect(lmp, r);
  pdtest::close_lammps(lmp);
  return r;
}

// fix balance every 50 steps weighted by the compute itself (or as given), 600 steps; the
// imbalance at every 100
Result run_fix_balance(MPI_Comm comm, const std::string &comm_style, const std::string &style,
                       bool patch, const std::string &weight = " weight var w")
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  pdtest::run(lmp, comm_style + "\n" + plate(patch) + "fix lb all balance 50 1.02 " + style +
                       weight + "\n");
  for (int k = 0; k < 6; k++) {
    pdtest::run(lmp, "run 100");
    if (k == 2) r.broken_before = pdtest::compute_vector(lmp, "bonds", 2);
    stage(lmp, r, "step " + std::to_string(100 * (k + 1)));
  }
  collect(lmp, r);
  pdtest::close_lammps(lmp);
  return r;
}

void compare(const Result &one, const Result &all, const std::string &what,
             double damage_tolerance = 1e-12)
{
  EXPECT_GT(all.broken, all.broken_before + 1000.0) << "bonds must break after balancing";
  EXPECT_EQ(one.broken, all.broken);
  EXPECT_NEAR(one.pe, all.pe, 1e-10 * std::fabs(one.pe));
  // the weight sums to the intact bonds, each counted once
  EXPECT_EQ(all.cost_sum, all.intact);
  EXPECT_EQ(one.cost_sum, one.intact);
  ASSERT_EQ((long) one.x.size(), kNodes);
  ASSERT_EQ((long) all.x.size(), kNodes);
  double worst_damage = 0.0, max_damage = 0.0;
  for (const auto &kv : one.damage) {
    worst_damage = std::max(worst_damage, std::fabs(kv.second - all.damage.at(kv.first)));
    max_damage = std::max(max_damage, kv.second);
  }
  const double worst_x = pdtest::max_difference(one.x, all.x);
  EXPECT_GT(max_damage, 0.5);
  EXPECT_LT(worst_damage, damage_tolerance);
  EXPECT_LT(worst_x, 1e-13);    // metres, finest spacing 5e-4
  std::string stages;
  for (const Stage &s : all.stages)
    stages += " | " + s.what + pdtest::format(": bonds %.3f atoms %.3f", s.bonds, s.atoms);
  int n;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  pdtest::report(what + pdtest::format(" on %g ranks", n) + stages +
                 pdtest::format(" | broken bonds %.0f (1 rank) %.0f, %.0f before; max |damage "
                                "diff| %.3g, max |x diff| %.3g m",
                                one.broken, all.broken, all.broken_before, worst_damage, worst_x));
}

void balance_command_case(const std::string &comm_style, const std::string &balance,
                          const std::string &what)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_GE(size, 2) << "run through mpirun -np 2 or more";
  Result one, all;
  auto run_on = [&](MPI_Comm comm) { return run_balance_command(comm, comm_style, balance); };
  if (!pdtest::on_one_and_all_ranks(run_on, one, all)) return;
  ASSERT_EQ(all.stages.size(), 3u);
  // the fine zones in the left half: the brick split is far off, by bonds and by atoms
  EXPECT_GT(all.stages[0].bonds, 1.4);
  // by bonds the balanced ranks are within 1 % of the mean bonds (a column of fine nodes is
  // about 2 % of the bonds), closer than by atom count
  EXPECT_LT(all.stages[2].bonds, 1.01);
  EXPECT_LT(all.stages[2].bonds, all.stages[1].bonds);
  compare(one, all, what);
}

void fix_balance_case(const std::string &comm_style, const std::string &style,
                      const std::string &what, bool patch = false)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_GE(size, 2) << "run through mpirun -np 2 or more";
  Result one, all;
  auto run_on = [&](MPI_Comm comm) { return run_fix_balance(comm, comm_style, style, patch); };
  if (!pdtest::on_one_and_all_ranks(run_on, one, all)) return;
  ASSERT_EQ(all.stages.size(), 6u);
  // rebalanced at every 50 steps by the bonds of then: within 10 % at each check
  for (const Stage &s : all.stages) EXPECT_LT(s.bonds, 1.1) << s.what;
  compare(one, all, what, patch ? 1e-10 : 1e-12);
}

}    // namespace

TEST(GradedBalance, BalanceShiftByBondsBetweenRunsAgreesWithOneRank)
{
  balance_command_case("comm_style brick", "balance 1.0 shift x 20 1.0", "balance shift");
}

TEST(GradedBalance, BalanceRcbByBondsBetweenRunsAgreesWithOneRank)
{
  balance_command_case("comm_style tiled", "balance 1.0 rcb", "balance rcb");
}

TEST(GradedBalance, FixBalanceShiftByBondsAgreesWithOneRank)
{
  fix_balance_case("comm_style brick", "shift x 10 1.02", "fix balance shift");
}

TEST(GradedBalance, FixBalanceRcbByBondsAgreesWithOneRank)
{
  fix_balance_case("comm_style tiled", "rcb", "fix balance rcb");
}

// the families with the patch-test correction (pd/bond's default on graded sets)
TEST(GradedBalance, FixBalanceShiftWithThePatchTestCorrectionAgreesWithOneRank)
{
  fix_balance_case("comm_style brick", "shift x 10 1.02", "fix balance shift, patch yes", true);
}

// fix balance by atom count: as bonds break in the damage zone, its nodes cost less than the
// others, and the bonds per rank drift away from their mean, which the weight by bonds keeps
TEST(GradedBalance, FixBalanceByAtomCountLeavesTheBondsLessBalanced)
{
  const Result atoms =
      run_fix_balance(MPI_COMM_WORLD, "comm_style brick", "shift x 10 1.02", false, "");
  const Result bonds =
      run_fix_balance(MPI_COMM_WORLD, "comm_style brick", "shift x 10 1.02", false);
  ASSERT_EQ(atoms.stages.size(), 6u);
  ASSERT_EQ(bonds.stages.size(), 6u);
  std::string line;
  for (size_t k = 0; k < atoms.stages.size(); k++)
    line += " | " + atoms.stages[k].what +
            pdtest::format(": by atoms: bonds %.3f atoms %.3f, by bonds: bonds %.3f atoms %.3f",
                           atoms.stages[k].bonds, atoms.stages[k].atoms, bonds.stages[k].bonds,
                           bonds.stages[k].atoms);
  pdtest::report("fix balance shift" + line);
  EXPECT_GT(atoms.stages.back().bonds, bonds.stages.back().bonds + 0.03);
}

// the compute straight in the balance command's variable: LAMMPS from 15 Jun 2023 on invokes
// it between runs (after a run has built the families), 29 Sep 2021 refuses it as not
// current; count
// family needs the ghost nodes, which the balance command has none of when it weighs
TEST(GradedBalance, ComputeInTheBalanceCommandBetweenRuns)
{
  LAMMPS *lmp = pdtest::open_lammps();
  pdtest::run(lmp, plate(false) + "compute fam all pd/bonds/atom count family\n"
                                  "variable wfam atom 1+c_fam\nrun 0 post no\n");
  // family counts: every intact bond on both of its nodes
  double fam = 0.0, cost = 0.0;
  for (const auto &kv : pdtest::per_atom_compute(lmp, "fam")) fam += kv.second;
  for (const auto &kv : pdtest::per_atom_compute(lmp, "cost")) cost += kv.second;
  const double intact =
      pdtest::compute_vector(lmp, "bonds", 1) - pdtest::compute_vector(lmp, "bonds", 2);
  EXPECT_EQ(cost, intact);
  EXPECT_EQ(fam, 2.0 * intact);
  const double brick = bond_imbalance(lmp);
  const std::string message = pdtest::error_of(lmp, "balance 1.0 shift x 20 1.0 weight var w");
#if LAMMPS_VERSION_NUMBER < 20230615
  EXPECT_NE(message.find("is not current"), std::string::npos) << message;
#else
  EXPECT_EQ(message, "");
  if (nprocs_of(lmp) > 1) {
    EXPECT_GT(brick, 1.4);
    EXPECT_LT(bond_imbalance(lmp), 1.1);
  }
  if (nprocs_of(lmp) > 1) {
    const std::string family = pdtest::error_of(lmp, "run 0 post no\n"
                                                     "balance 1.0 shift x 20 1.0 weight var wfam");
    EXPECT_NE(family.find("count family needs the partner node"), std::string::npos) << family;
  }
#endif
  pdtest::close_lammps(lmp);
}
