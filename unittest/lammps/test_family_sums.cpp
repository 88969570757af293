/* the family fix's per-node sum of a state-based model (PDBondModel::keeps_family_sum): a
   leaf of pd/bond defined here keeps m_i = sum_j |xi|^2 w V_j, the weighted volume of the
   linear peridynamic solid with omega = 1. Checked against the lattice sum of a periodic
   simple cubic block (written here), kept when a pre-crack breaks bonds, carried through
   sorting and a restart file. */

#include "lmp_fixture.h"

#include "atom.h"
#include "fix_pd_family.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "pair_pd_bond.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::format;
using pdtest::run;

namespace {

constexpr double kA = 1.0e-3;    // lattice constant
constexpr double kM = 3.0015;    // delta / a
constexpr int kCells = 10;

class PairPDBondWithSum : public LAMMPS_NS::PairPDBond {
 public:
  explicit PairPDBondWithSum(LAMMPS *lmp) : PairPDBond(lmp) {}
  bool keeps_family_sum() const override { return true; }
  double family_sum_term(int, int, double r0, double weight, double) const override
  {
    return r0 * r0 * weight;
  }
};

LAMMPS_NS::Pair *make_pair(LAMMPS *lmp)
{
  return new PairPDBondWithSum(lmp);
}

LAMMPS *open_with_style()
{
  LAMMPS *lmp = pdtest::open_lammps();
  (*lmp->force->pair_map)["pd/bond/sum"] = &make_pair;
  return lmp;
}

// pd/bond's default partial volumes (HHB): full inside delta - a/2, linear to delta + a/2;
// the lattice sum of |xi|^2 w V
double lattice_sum()
{
  const double delta = kM * kA, v = kA * kA * kA;
  double m = 0.0;
  const int n = (int) std::ceil(kM) + 1;
  for (int i = -n; i <= n; i++)
    for (int j = -n; j <= n; j++)
      for (int k = -n; k <= n; k++) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double r = kA * std::sqrt((double) (i * i + j * j + k * k));
        const double w = pdtest::hhb_fraction(r, delta, kA);
        if (w > 1.0e-12) m += r * r * w * v;
      }
  return m;
}

const char *kBlock = R"(
units si
atom_style peri
atom_modify map array
boundary p p p
lattice sc %g
region box block 0 %g 0 %g 0 %g
create_box 1 box
create_atoms 1 box
set group all density 2440
set group all volume %g
pair_style pd/bond/sum
pair_coeff 1 1 72e9 3.8 %.17g
timestep 1e-8
)";

std::string block()
{
  return format(kBlock, kA, kCells, kCells, kCells, kA * kA * kA, kM * kA) +
         format("neighbor %g bin\n", 0.2 * kA);
}

// a pre-crack in the plane z = 5.5 a over half the block in x: it cuts bonds, and the
// families stay within one piece
std::string precrack()
{
  char line[256];
  std::snprintf(line, sizeof(line), "fix cut all pd/precrack rect 0 0 %.17g %.17g 0 0 0 %.17g 0\n",
                5.5 * kA, 5.0 * kA, (double) kCells * kA);
  return line;
}

std::map<long, double> sums(LAMMPS *lmp)
{
  auto family = LAMMPS_NS::FixPDFamily::find(lmp->modify);
  std::map<long, double> out;
  const double *m = family ? family->family_sum0() : nullptr;
  if (!m) return out;
  for (int i = 0; i < lmp->atom->nlocal; i++) out[(long) lmp->atom->tag[i]] = m[i];
  return out;
}

}    // namespace

TEST(FamilySums, EqualTheLatticeSumAndStayWhenBondsBreak)
{
  LAMMPS *lmp = open_with_style();
  run(lmp, block() + "run 0\n");
  const auto built = sums(lmp);
  ASSERT_EQ((int) built.size(), kCells * kCells * kCells);
  const double expected = lattice_sum();
  for (const auto &kv : built) ASSERT_NEAR(kv.second, expected, 1e-12 * expected) << kv.first;
  pdtest::report(
      format("m_i of the block: %.10g (lattice sum %.10g)", built.begin()->second, expected));

  // a pre-crack across the block breaks bonds: the family volume falls, m stays
  run(lmp, precrack() + "run 0\n");
  const double broken = pdtest::evaluate(lmp, "f_PD_FAMILY[2]");
  ASSERT_GT(broken, 100.0);
  for (const auto &kv : sums(lmp)) EXPECT_EQ(kv.second, built.at(kv.first)) << kv.first;

  // sorting moves the nodes in memory (and migration would between ranks): the sums go along
  run(lmp, "atom_modify sort 1 0.0\nvelocity all create 1e-3 1 dist gaussian\nrun 3\n");
  for (const auto &kv : sums(lmp)) EXPECT_EQ(kv.second, built.at(kv.first)) << kv.first;
  pdtest::close_lammps(lmp);
}

TEST(FamilySums, SurviveARestartFile)
{
  const std::string file = "family_sums.restart";
  LAMMPS *lmp = open_with_style();
  run(lmp, block() + precrack() + "run 0\n");
  const auto before = sums(lmp);
  run(lmp, "write_restart " + file + "\n");
  pdtest::close_lammps(lmp);

  lmp = open_with_style();
  run(lmp, "read_restart " + file + "\nrun 0\n");
  const auto after = sums(lmp);
  ASSERT_EQ(after.size(), before.size());
  for (const auto &kv : after) EXPECT_EQ(kv.second, before.at(kv.first)) << kv.first;
  pdtest::close_lammps(lmp);
  std::remove(file.c_str());
}

TEST(FamilySums, AbsentForAModelThatKeepsNone)
{
  LAMMPS *lmp = pdtest::open_lammps();
  std::string deck = block();
  deck.replace(deck.find("pd/bond/sum"), 11, "pd/bond");
  run(lmp, deck + "run 0\n");
  EXPECT_EQ(LAMMPS_NS::FixPDFamily::find(lmp->modify)->family_sum0(), nullptr);
  pdtest::close_lammps(lmp);
}
