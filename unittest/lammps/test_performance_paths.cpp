/* PDFRAC tests: the fast paths give the results of the plain ones.
   OpenMP threads vs one thread, the geometry table vs per-bond storage, the memory per
   bond, and contact pairs cached between reneighbourings vs peri/pmb. */

#include "lmp_fixture.h"
#include "squeezed_block.h"

#include "atom.h"
#include "compute.h"
#include "fix_pd_family.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "pdfrac_compat.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {
LAMMPS_NS::FixPDFamily *family_of(LAMMPS *lmp)
{
  return dynamic_cast<LAMMPS_NS::FixPDFamily *>(
      pdfrac::compat::fix_by_id(lmp->modify, "PD_FAMILY"));
}

// a plate with a pre-crack pulled apart: bonds break along a growing crack
std::string cracked_plate(const std::string &pair_style)
{
  return R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.0005 origin 0.5 0.5 0
region plate block 0 50 0 26 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 2.5e-7
set group all density 2440
)" + pair_style +
         R"(
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.0065 0.012 0.0065
region top block INF INF 25 26 INF INF
region bottom block INF INF 0 1 INF INF
group top region top
group bottom region bottom
fix pull_top top addforce 0.0 5.0e10 0.0
fix pull_bottom bottom addforce 0.0 -5.0e10 0.0
fix nve all nve
compute bonds all pd/bonds
compute pea all pe/atom
compute pesum all reduce sum c_pea
thermo_style custom step pe ke press c_bonds[2] c_pesum
timestep 5.0e-8
)";
}

// a periodic sc block, deformed so that bonds break (compat pmb, peri/pmb's numbers)
std::string breaking_block(const std::string &pair_lines, int cells = 9)
{
  const std::string n = std::to_string(cells);
  return R"(
units si
boundary p p p
atom_style peri
atom_modify map array
lattice sc 0.0005
region box block 0 )" +
         n + " 0 " + n + " 0 " + n + R"(
create_box 1 box
create_atoms 1 box
set group all volume 1.25e-10
set group all density 2200
)" + pair_lines +
         R"(
neighbor 0.0001 bin
thermo_style custom step pe press
run 0
variable ux atom 0.00001*sin(2*PI*x/lx)+0.000003*cos(2*PI*y/ly)*sin(4*PI*z/lz)
displace_atoms all move v_ux 0 0 units box
change_box all x scale 1.0005 remap
fix nve all nve
timestep 1.0e-8
)";
}

// the same commands with one thread and with two (package omp 2, suffix omp)
struct ThreadPair {
  LAMMPS *one = nullptr, *two = nullptr;
  explicit ThreadPair(int nthreads = 2)
  {
    one = pdtest::open_lammps();
    two = pdtest::open_lammps();
    run(two, "package omp " + std::to_string(nthreads) + "\nsuffix omp");
  }
  ~ThreadPair()
  {
    pdtest::close_lammps(one);
    pdtest::close_lammps(two);
  }
  void both(const std::string &commands)
  {
    run(one, commands);
    run(two, commands);
  }
};

void expect_same_state(LAMMPS *a, LAMMPS *b, double spacing)
{
  EXPECT_EQ(evaluate(a, "f_PD_FAMILY[2]"), evaluate(b, "f_PD_FAMILY[2]"));
  const double dx = pdtest::max_difference(pdtest::positions(a), pdtest::positions(b));
  const double df = pdtest::max_relative_difference(pdtest::forces(a), pdtest::forces(b));
  report(format("broken bonds %.0f; max |x1 - x2| = %.3g spacings, forces %.3g relative",
                evaluate(a, "f_PD_FAMILY[2]"), dx / spacing, df));
  EXPECT_LT(dx, 1e-10 * spacing);
  EXPECT_LT(df, 1e-9);
  const double pe = evaluate(a, "pe");
  EXPECT_NEAR(evaluate(b, "pe"), pe, 1e-10 * std::fabs(pe));
  const double press = evaluate(a, "press");
  EXPECT_NEAR(evaluate(b, "press"), press, 1e-10 * std::fabs(press));
}

// the squeezed block with the given boundaries on 1 and 2 threads (in t), after checking
// that contact changes the run
void squeeze_on_threads(ThreadPair &t, const std::string &boundary)
{
  const std::string coeff = "pair_coeff * * raw 1.6863e22 0.0015001 0.5";
  t.both(pdtest::squeezed_block_nodes(boundary) + "pair_style pd/bond compat pmb\n" + coeff +
         pdtest::squeezed_block_run() + "thermo_style custom step pe press\nrun 0 post no");
  LAMMPS *none = pdtest::open_lammps();
  run(none, pdtest::squeezed_block_nodes(boundary) +
                "pair_style pd/bond compat pmb contact none\n" + coeff +
                pdtest::squeezed_block_run());
  EXPECT_GT(pdtest::max_difference(pdtest::positions(t.one), pdtest::positions(none)), 1e-9)
      << "contact must be engaged in this run";
  pdtest::close_lammps(none);
}

}    // namespace

/* ----------------------------------------------------------------------
   threads
------------------------------------------------------------------------- */

TEST(Threads, TwoThreadsFollowOneThreadThroughCrackGrowth)
{
  ThreadPair t;
  t.both(cracked_plate("pair_style pd/bond") + "run 400");
  EXPECT_EQ(std::string(t.two->force->pair_style), "pd/bond/omp");
  EXPECT_EQ(std::string(t.one->force->pair_style), "pd/bond");
  EXPECT_GT(evaluate(t.one, "f_PD_FAMILY[2]"), 200.0) << "the crack must grow";
  expect_same_state(t.one, t.two, 0.0005);
  // per-atom energy, summed over the threads' own arrays
  const auto e1 = pdtest::per_atom_compute(t.one, "pea");
  const auto e2 = pdtest::per_atom_compute(t.two, "pea");
  double de = 0.0, emax = 0.0;
  for (const auto &kv : e1) {
    de = std::max(de, std::fabs(kv.second - e2.at(kv.first)));
    emax = std::max(emax, std::fabs(kv.second));
  }
  EXPECT_GT(emax, 0.0);
  // the round-off of 400 steps of crack growth: up to 4e-10 of the largest at the tips
  // (a thread's array left out would be of the order of the energies themselves)
  EXPECT_LT(de, 1e-8 * emax);
}

TEST(Threads, CompatPmbWithAlphaTwoThreadsMatchOneThread)
{
  // alpha > 0: every step sums the next critical stretch over both ends of the bonds
  ThreadPair t;
  t.both(breaking_block("pair_style pd/bond compat pmb\n"
                        "pair_coeff * * raw 1.6863e22 0.0015001 0.0004 0.25") +
         "run 60");
  EXPECT_GT(evaluate(t.one, "f_PD_FAMILY[2]"), 0.0) << "the test needs broken bonds";
  expect_same_state(t.one, t.two, 0.0005);
  // the node s0 that the next step uses
  double ds = 0.0;
  const double *s1 = t.one->atom->s0, *s2 = t.two->atom->s0;
  const auto *tag1 = t.one->atom->tag, *tag2 = t.two->atom->tag;
  std::map<long, double> s0_one;
  for (int i = 0; i < t.one->atom->nlocal; i++) s0_one[tag1[i]] = s1[i];
  for (int i = 0; i < t.two->atom->nlocal; i++)
    ds = std::max(ds, std::fabs(s2[i] - s0_one.at(tag2[i])));
  EXPECT_LT(ds, 1e-15);
}

// contact: the threads count the nodes out of their slack, one of them finds their pairs
// again (the squeezed block: contact engaged, candidates refreshed during the run)
TEST(Threads, ContactTwoThreadsMatchOneThread)
{
  ThreadPair t;
  squeeze_on_threads(t, "s s s");
  expect_same_state(t.one, t.two, 0.0005);
}

// contact across a periodic boundary with the bonds to ghosts on the first thread: the two
// ends of the squeezed block meet through the periodic x boundary, so contact pairs with a
// ghost (the first thread's) come and go with the reneighbourings
TEST(Threads, ContactWithGhostsTwoThreadsMatchOneThread)
{
  ThreadPair t;
  squeeze_on_threads(t, "p s s");
  int dim = -1;
  const auto *share = (const double *) t.two->force->pair->extract("ghost_share", dim);
  ASSERT_NE(share, nullptr);
  EXPECT_GT(*share, 0.0) << "the bonds to ghosts must be on the first thread";
  expect_same_state(t.one, t.two, 0.0005);
}

// a periodic block on one rank: the bonds to ghosts on the first thread, the others only
// reading and writing local nodes, rows ordered local partners first and kept so while bonds
// break and the atoms are reneighboured and sorted; forces summed by the style (and by
// LAMMPS's OPENMP package when a per-atom compute asks for energies); with 3 threads the
// rows handed over are split between two others
TEST(Threads, BondsToGhostsOnTheFirstThreadFollowOneThread)
{
  for (const int nthreads : {2, 3})
    for (const bool per_atom : {false, true}) {
      if (nthreads == 3 && per_atom) continue;
      ThreadPair t(nthreads);
      t.both(breaking_block("pair_style pd/bond compat pmb\n"
                            "pair_coeff * * raw 1.6863e22 0.0015001 0.007",
                            14) +
             "variable vx atom 0.3*sin(2*PI*z/lz)\nvariable vy atom 0.3*cos(2*PI*x/lx)\n"
             "velocity all set v_vx v_vy 0\n"
             "neighbor 0.00003 bin\nneigh_modify every 10 delay 0 check no\n"
             "atom_modify sort 20 0.0011\n" +
             (per_atom ? "compute pea all pe/atom\ncompute pesum all reduce sum c_pea\n"
                         "thermo_style custom step pe press c_pesum\nthermo 10\n"
                       : "") +
             "run 120");
      int dim = -1;
      const auto *share = (const double *) t.two->force->pair->extract("ghost_share", dim);
      ASSERT_NE(share, nullptr);
      report(std::to_string(nthreads) + " threads, " +
             std::string(per_atom ? "with pe/atom: " : "forces summed by the style: ") +
             format("first thread's share in bonds to ghosts %.2f, %.0f reneighbourings", *share,
                    (double) t.two->neighbor->ncalls));
      EXPECT_GT(*share, 0.1) << "the bonds to ghosts must be on the first thread";
      EXPECT_GT(t.two->neighbor->ncalls, 5);
      EXPECT_GT(evaluate(t.one, "f_PD_FAMILY[2]"), 1000.0) << "the test needs broken bonds";
      expect_same_state(t.one, t.two, 0.0005);
    }
}

TEST(Threads, DamageLawTwoThreadsMatchOneThread)
{
  ThreadPair t;
  t.both(cracked_plate("pair_style pd/bond damage 2.0 0.2") + "run 400");
  EXPECT_GT(evaluate(t.one, "f_PD_FAMILY[2]"), 100.0);
  expect_same_state(t.one, t.two, 0.0005);
}

/* ----------------------------------------------------------------------
   geometry storage
------------------------------------------------------------------------- */

TEST(Storage, TableAndPerBondStorageGiveTheSameCrack)
{
  LAMMPS *table = pdtest::open_lammps();
  LAMMPS *bond = pdtest::open_lammps();
  run(table, cracked_plate("pair_style pd/bond surface energy") + "run 300");
  run(bond, cracked_plate("pair_style pd/bond surface energy storage bond") + "run 300");
  auto ft = family_of(table), fb = family_of(bond);
  ASSERT_TRUE(ft && fb);
  EXPECT_TRUE(ft->table_storage());
  EXPECT_FALSE(fb->table_storage());
  report(format("surface-corrected plate: %.0f distinct geometries for %.0f bonds",
                (double) ft->geometry_table().size(), evaluate(table, "f_PD_FAMILY[1]")));
  EXPECT_GT(evaluate(table, "f_PD_FAMILY[2]"), 100.0);
  EXPECT_EQ(evaluate(table, "f_PD_FAMILY[2]"), evaluate(bond, "f_PD_FAMILY[2]"));
  // the same numbers in a different place: the same trajectory bit for bit
  EXPECT_EQ(pdtest::max_difference(pdtest::positions(table), pdtest::positions(bond)), 0.0);
  pdtest::close_lammps(table);
  pdtest::close_lammps(bond);
}

// One rank, no periodic images: a reneighbouring that moves no atom in memory keeps the
// partners' local indices (no round trip through the atom IDs); when LAMMPS sorts the atoms
// during the run, the partners go through their IDs. Both follow the run without
// reneighbouring to round-off (the order of the sums; partners mixed up would move nodes by
// a good part of a spacing).
TEST(Storage, ReneighbouringOnOneRankKeepsOrMapsThePartners)
{
  const std::string often = "neighbor 0.00002 bin\nneigh_modify every 1 delay 0 check yes\n";
  LAMMPS *kept = pdtest::open_lammps();
  LAMMPS *never = pdtest::open_lammps();
  LAMMPS *sorted = pdtest::open_lammps();
  run(kept, cracked_plate("pair_style pd/bond") + often + "atom_modify sort 0 0.0\nrun 300");
  run(never,
      cracked_plate("pair_style pd/bond") + "neighbor 0.003 bin\natom_modify sort 0 0.0\nrun 300");
  run(sorted, cracked_plate("pair_style pd/bond") + often + "atom_modify sort 10 0.0023\nrun 300");
  const double broken = evaluate(kept, "f_PD_FAMILY[2]");
  report(format("reneighbourings: %.0f, %.0f without sorting and %.0f with a larger skin; "
                "broken bonds %.0f",
                (double) sorted->neighbor->ncalls, (double) kept->neighbor->ncalls,
                (double) never->neighbor->ncalls, broken));
  EXPECT_GT(kept->neighbor->ncalls, 20);
  EXPECT_GT(sorted->neighbor->ncalls, 20);
  EXPECT_LT(never->neighbor->ncalls, 3);
  // the sorted run did move the atoms in memory (the ID path was taken)
  int moved_in_memory = 0;
  for (int i = 0; i < kept->atom->nlocal; i++)
    moved_in_memory += kept->atom->tag[i] != sorted->atom->tag[i] ? 1 : 0;
  EXPECT_GT(moved_in_memory, 0);
  EXPECT_GT(broken, 100.0) << "the crack must grow";
  EXPECT_EQ(evaluate(never, "f_PD_FAMILY[2]"), broken);
  EXPECT_EQ(evaluate(sorted, "f_PD_FAMILY[2]"), broken);
  const double dkept = pdtest::max_difference(pdtest::positions(kept), pdtest::positions(never));
  const double dsorted =
      pdtest::max_difference(pdtest::positions(sorted), pdtest::positions(never));
  report(format("max |x - x_never|: %.3g spacings kept, %.3g sorted", dkept / 0.0005,
                dsorted / 0.0005));
  EXPECT_LT(dkept, 1e-10 * 0.0005);
  EXPECT_LT(dsorted, 1e-10 * 0.0005);
  pdtest::close_lammps(kept);
  pdtest::close_lammps(never);
  pdtest::close_lammps(sorted);
}

TEST(Storage, GridBlockNeedsAtMost12BytesPerBond)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, breaking_block("pair_style pd/bond compat pmb\n"
                          "pair_coeff * * raw 1.6863e22 0.0015001 0.0004 0.25"));
  auto fam = family_of(lmp);
  ASSERT_TRUE(fam);
  const double bonds = evaluate(lmp, "f_PD_FAMILY[1]");
  const double per_bond = fam->memory_usage() / bonds;
  report(format("%.0f bonds, %.0f distinct geometries, %.0f bytes per bond stored, "
                "%.2f bytes per bond with the per-atom arrays",
                bonds, (double) fam->geometry_table().size(), fam->bytes_per_bond(), per_bond));
  EXPECT_TRUE(fam->table_storage());
  EXPECT_EQ(fam->bytes_per_bond(), sizeof(LAMMPS_NS::tagint) + 2.0);
  if (sizeof(LAMMPS_NS::tagint) == 4) EXPECT_LE(per_bond, 12.0);
  pdtest::close_lammps(lmp);
}

// every node moved off the grid at random: (nearly) every bond has its own length. cells:
// edge of the block; the build finds too many distinct geometries either while it scans the
// bonds (more than it keeps) or when it makes the table (more than the table holds)
static void check_irregular_block_falls_back(int cells)
{
  const std::string block = format(R"(
units si
boundary p p p
atom_style peri
atom_modify map array
lattice sc 0.0005
region box block 0 %.0f 0 %.0f 0 %.0f
create_box 1 box
create_atoms 1 box
set group all volume 1.25e-10
set group all density 2200
displace_atoms all random 0.00004 0.00004 0.00004 4711 units box
)",
                                   cells, cells, cells);
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  const std::string tail = R"(
neighbor 0.0001 bin
run 0
variable ux atom 0.00001*sin(2*PI*x/lx)
displace_atoms all move v_ux 0 0 units box
run 0
)";
  run(pmb, block + "pair_style peri/pmb\npair_coeff * * 1.6863e22 0.0015001 0.0005 0.0" + tail);
  run(pd, block + "pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.0005" +
              tail);
  auto fam = family_of(pd);
  ASSERT_TRUE(fam);
  EXPECT_FALSE(fam->table_storage());
  EXPECT_EQ(fam->bytes_per_bond(), sizeof(LAMMPS_NS::tagint) + 17.0);
  const double df = pdtest::max_relative_difference(pdtest::forces(pmb), pdtest::forces(pd));
  report(format("irregular block of %.0f^3 nodes, %.0f bonds stored per bond: forces vs peri/pmb "
                "%.3g",
                cells, evaluate(pd, "f_PD_FAMILY[1]"), df));
  EXPECT_LT(df, 1e-10);
  // asking for the table is an error that says why
  LAMMPS *strict = pdtest::open_lammps();
  const std::string msg =
      pdtest::error_of(strict, block + "pair_style pd/bond compat pmb storage table\n"
                                       "pair_coeff * * raw 1.6863e22 0.0015001 0.0005\nrun 0");
  EXPECT_NE(msg.find("storage table"), std::string::npos) << msg;
  EXPECT_NE(msg.find("distinct bond geometries"), std::string::npos) << msg;
  pdtest::close_lammps(strict);
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
}

// 649,000 bonds: more distinct values than the build keeps while it scans
TEST(Storage, IrregularNodesFallBackToPerBondStorageAndMatchPeriPmb)
{
  check_irregular_block_falls_back(22);
}

// 167,000 bonds: the build keeps them all, the table cannot
TEST(Storage, IrregularNodesFallBackWhenTheTableIsMade)
{
  check_irregular_block_falls_back(14);
}

/* ----------------------------------------------------------------------
   contact pairs found at reneighbouring, used until the next one
------------------------------------------------------------------------- */

// the squeezed block's run (squeezed_block.h) with peri/pmb, pd/bond compat pmb and pd/bond
// without contact: how far pd/bond ends from peri/pmb, how far it would without contact, and
// the ghosts pd/bond counted in its contact scan every step (of all its ghosts)
struct ContactRun {
  double dx, dnone, counted, nghost;
};

ContactRun contact_against_peri_pmb(const std::string &boundary, const std::string &tail)
{
  const std::string block = pdtest::squeezed_block_nodes(boundary);
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  LAMMPS *none = pdtest::open_lammps();
  run(pmb, block + "pair_style peri/pmb\npair_coeff * * 1.6863e22 0.0015001 0.5 0.0" + tail);
  run(pd,
      block + "pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.5" + tail);
  run(none, block +
                "pair_style pd/bond compat pmb contact none\n"
                "pair_coeff * * raw 1.6863e22 0.0015001 0.5" +
                tail);
  int dim = -1;
  const auto *counted = (const double *) pd->force->pair->extract("contact_counted_ghosts", dim);
  const auto xp = pdtest::positions(pmb);
  const ContactRun result = {pdtest::max_difference(xp, pdtest::positions(pd)),
                             pdtest::max_difference(xp, pdtest::positions(none)),
                             counted ? *counted : -1.0, (double) pd->atom->nghost};
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
  pdtest::close_lammps(none);
  return result;
}

TEST(Contact, CachedPairsFollowPeriPmbThroughACompression)
{
  // neighbours come inside the contact distance
  const ContactRun r = contact_against_peri_pmb("s s s", pdtest::squeezed_block_run());
  report(format("compressed block, 400 steps: |x_pd - x_pmb| = %.3g m, without contact "
                "%.3g m",
                r.dx, r.dnone));
  EXPECT_GT(r.dnone, 1e-9) << "contact must be engaged in this run";
  EXPECT_LT(r.dx, 1e-13);
}

// contact through a periodic boundary on one rank: every ghost is an image of a local node,
// which the pair style does not count every step (the image moves with its node). The block
// is stretched from its middle, so that its two ends collide through the periodic boundary:
// pd/bond follows peri/pmb, and contact matters in this run
TEST(Contact, PeriodicImagesFollowTheirNodesAndPeriPmb)
{
  std::string tail = pdtest::squeezed_block_run();
  const size_t at = tail.find("-400.0*");
  ASSERT_NE(at, std::string::npos);
  tail.erase(at, 1);
  const ContactRun r = contact_against_peri_pmb("p s s", tail);
  report(format("block stretched, ends colliding through the periodic boundary, 400 steps: "
                "|x_pd - x_pmb| = %.3g m, without contact %.3g m; ghosts counted every step "
                "%.0f of %.0f",
                r.dx, r.dnone, r.counted, r.nghost));
  EXPECT_GT(r.dnone, 1e-9) << "contact must be engaged in this run";
  EXPECT_LT(r.dx, 1e-13);
  EXPECT_GT(r.nghost, 0.0);
  EXPECT_EQ(r.counted, 0.0) << "on one rank every ghost is an image of a local node";
}

// a fix that changes the box moves the images apart from their nodes: all ghosts are
// counted, and the contact distance follows the minimum image of the reference positions in
// the current box at every step, as in peri/pmb (the block shrinks 5 % while its ends
// collide through the periodic boundary)
TEST(Contact, PeriodicContactInAChangingBoxFollowsPeriPmb)
{
  std::string tail = pdtest::squeezed_block_run();
  tail.erase(tail.find("-400.0*"), 1);
  tail.insert(tail.find("run 400"), "fix shrink all deform 1 x scale 0.95 remap x\n");
  const ContactRun r = contact_against_peri_pmb("p s s", tail);
  report(format("ends colliding through a shrinking periodic box, 400 steps: |x_pd - x_pmb| = "
                "%.3g m, without contact %.3g m; ghosts counted every step %.0f of %.0f",
                r.dx, r.dnone, r.counted, r.nghost));
  EXPECT_GT(r.dnone, 1e-9) << "contact must be engaged in this run";
  EXPECT_LT(r.dx, 1e-13);
  EXPECT_GT(r.nghost, 0.0);
  EXPECT_EQ(r.counted, r.nghost) << "a changing box moves the images apart from their nodes";
}

/* ----------------------------------------------------------------------
   node damage: a compute called again subtracts the bonds broken since its last sum
------------------------------------------------------------------------- */

namespace {
// the per-atom vector of compute id as it stands (not computed again), by atom ID
std::map<long, double> current_per_atom(LAMMPS *lmp, const std::string &id)
{
  auto *c = lmp->modify->compute[lmp->modify->find_compute(id)];
  std::map<long, double> out;
  for (int i = 0; i < lmp->atom->nlocal; i++) out[(long) lmp->atom->tag[i]] = c->vector_atom[i];
  return out;
}

// the cracked plate grows its crack while pd/damage/atom and pd/cracktip are asked every 10
// steps; then a new pd/damage/atom sums over all bonds once: the same damage
void expect_damage_since_last_equals_a_full_sum(const std::string &before)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, before + cracked_plate("pair_style pd/bond") +
               "compute dmg all pd/damage/atom\ncompute dmax all reduce max c_dmg\n"
               "compute tips all pd/cracktip seed 0.012 0.0065\n"
               "thermo_style custom step c_bonds[2] c_dmax c_tips[1]\nthermo 10\nrun 400");
  const double broken = evaluate(lmp, "c_bonds[2]");
  const auto since_last = current_per_atom(lmp, "dmg");
  const double sums_since_last = (double) family_of(lmp)->damage_sums_since_last;
  run(lmp, "compute full all pd/damage/atom\ncompute fmax all reduce max c_full\n"
           "thermo_style custom step c_bonds[2] c_fmax\nrun 0 post no");
  const auto full = current_per_atom(lmp, "full");
  double diff = 0.0, dmax = 0.0;
  for (const auto &kv : full) {
    diff = std::max(diff, std::fabs(kv.second - since_last.at(kv.first)));
    dmax = std::max(dmax, kv.second);
  }
  report(format("%.0f bonds broken; %.0f damage sums of the bonds broken since the last; "
                "largest damage %.3f, max |d - d_full| = %.3g",
                broken, sums_since_last, dmax, diff));
  EXPECT_GT(broken, 200.0) << "the crack must grow";
  EXPECT_GT(sums_since_last, 40.0) << "the computes must subtract between their calls";
  EXPECT_GT(dmax, 0.3);
  EXPECT_LT(diff, 1e-12);
  pdtest::close_lammps(lmp);
}
}    // namespace

TEST(Damage, SumOfTheBondsBrokenSinceEqualsAFullSum)
{
  expect_damage_since_last_equals_a_full_sum("");
}

TEST(Damage, SumOfTheBondsBrokenSinceEqualsAFullSumOnTwoThreads)
{
  expect_damage_since_last_equals_a_full_sum("package omp 2\nsuffix omp\n");
}
