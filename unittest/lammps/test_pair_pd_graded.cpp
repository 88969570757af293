/* pair_style pd/bond on graded node sets (pd/graded): the patch test of each rule for bonds
   across horizons, with and without the patch-test correction, on a free 2D strip whose
   right half has half the spacing (and horizon) of its left half: under an affine
   displacement the nodes away from the free edges feel the ghost forces of the change of
   resolution, against the largest force of a free edge. Newton's third law; bonds of a
   one-level set whose horizon differs from pair_coeff's are those of a pair_coeff at that
   horizon (micromodulus and critical stretch scaled from the reference, breaking
   included); the stable time step of the finest nodes; restart continues bit for bit.
   (1 against 2 ranks: unittest/mpi/test_graded_ranks.cpp.) */

#include "graded_plate.h"
#include "lmp_fixture.h"

#include "fix_pd_family.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <unistd.h>
#include <string>
#include <vector>

using LAMMPS_NS::FixPDFamily;
using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::run;

namespace {

// an empty 2D box [0, lx] x [0, 0.02] (units si) for 1 mm thick nodes
std::string box(double lx, int ntypes = 1, double ly = 0.02)
{
  return format("units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map "
                "array\nregion box block 0 %g 0 %g -0.001 0.001 units box\ncreate_box %g box\n",
                lx, ly, ntypes);
}

// 80 x 20 mm, 1 mm thick; cells of 2 mm for x < 40 mm and 1 mm beyond, m = 3
const char *kStripNodes =
    "pd/graded 1 0.002 m 3 density 2440 thickness 0.001 region box zone 1 0.04 INF EDGE EDGE\n";
const std::string kStrip = box(0.08) + kStripNodes;

// an affine displacement of the built families (strains of 1e-6: no bond breaks, the forces
// are linear in it to 1e-6), and the largest force of the nodes farther
// than 8 mm (1.33 coarse horizons) from every edge (c_inner) and of the others (c_edge)
const char *kAffine = R"lmp(
run 0
variable ux atom x+1e-6*x+0.5e-6*y
variable uy atom y+0.3e-6*x-0.7e-6*y
set group all x v_ux
set group all y v_uy
variable fm atom sqrt(fx*fx+fy*fy)
variable inner atom "(x>0.0080001)*(x<0.0720001)*(y>0.008)*(y<0.0120001)"
variable fin atom v_fm*v_inner
variable fout atom v_fm*(1-v_inner)
compute vol all property/atom vfrac
variable vfx atom c_vol*fx
variable vfy atom c_vol*fy
variable fa atom c_vol*(abs(fx)+abs(fy))
compute inner all reduce max v_fin
compute edge all reduce max v_fout
compute fsum all reduce sum v_vfx v_vfy v_fa
thermo_style custom step pe c_inner c_edge c_fsum[*]
run 0
)lmp";

// after the nodes and pair lines of setup: a run 0, an affine displacement of strains 1e-6
// (3D: z too), then the largest force of the nodes flagged by the atom-style formula inner,
// against the largest of the others for which counted is nonzero; and the correction's
// bond factors
double ghost_ratio(const std::string &setup, int dim, const std::string &inner,
                   const std::string &counted, double &lo, double &hi)
{
  LAMMPS *lmp = pdtest::open_lammps();
  std::string affine =
      "run 0\nvariable ux atom x+1e-6*x+0.5e-6*y" + std::string(dim == 3 ? "-0.2e-6*z" : "") +
      "\nvariable uy atom y+0.3e-6*x-0.7e-6*y" + std::string(dim == 3 ? "+0.4e-6*z" : "") +
      "\nset group all x v_ux\nset group all y v_uy\n";
  if (dim == 3)
    affine += "variable uz atom z+0.1e-6*x+0.2e-6*y-0.3e-6*z\nset group all z v_uz\n"
              "variable fm atom sqrt(fx*fx+fy*fy+fz*fz)\n";
  else
    affine += "variable fm atom sqrt(fx*fx+fy*fy)\n";
  run(lmp, setup + affine + "variable inner atom \"" + inner +
               "\"\nvariable fin atom v_fm*v_inner\nvariable fout atom v_fm*(1-v_inner)*(" +
               counted +
               ")\ncompute inner all reduce max v_fin\ncompute edge all reduce max v_fout\n"
               "thermo_style custom step pe c_inner c_edge\nrun 0\n");
  const double g = evaluate(lmp, "c_inner") / evaluate(lmp, "c_edge");
  pdtest::patch_factors(lmp, lo, hi);
  pdtest::close_lammps(lmp);
  return g;
}

// the strip stretched at a strain rate of 100/s until bonds break (150 steps)
const std::string kStretch = R"(
fix nve all nve
timestep 2e-8
run 0
variable vx atom 4.0*(x-0.04)/0.04
velocity all set v_vx NULL NULL
run 150
)";

struct Patch {
  double ghost;       // largest inner force / largest edge force
  double momentum;    // |sum V f| / sum V |f| (f: force densities)
  double lo, hi;      // the correction's bond factors (1, 1 without it)
};

Patch patch_test(const std::string &rule, bool corrected)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kStrip + format("pair_style pd/bond model plane/stress thickness 0.001 volume hhb ") +
               "horizons " + rule + (corrected ? " patch yes" : " patch no") +
               "\npair_coeff 1 1 72e9 3.8 0.003\n" + kAffine);
  Patch p;
  p.ghost = evaluate(lmp, "c_inner") / evaluate(lmp, "c_edge");
  p.momentum = std::hypot(evaluate(lmp, "c_fsum[1]"), evaluate(lmp, "c_fsum[2]")) /
               evaluate(lmp, "c_fsum[3]");
  pdtest::patch_factors(lmp, p.lo, p.hi);
  pdtest::close_lammps(lmp);
  return p;
}

}    // namespace

// every rule leaves ghost forces of 0.2-0.4 of a free edge's force without the correction,
// and below 1e-5 with it (measured 6e-8 to 5e-7); momentum to round-off either way
TEST(PairPDGraded, PatchTestOfEachRuleWithAndWithoutTheCorrection)
{
  for (const char *rule : {"mean", "min", "max", "dual"}) {
    const Patch plain = patch_test(rule, false);
    const Patch fixed = patch_test(rule, true);
    EXPECT_GT(plain.ghost, 0.05) << rule;
    EXPECT_LT(fixed.ghost, 1.0e-5) << rule;
    EXPECT_LT(plain.momentum, 1.0e-12) << rule;
    EXPECT_LT(fixed.momentum, 1.0e-12) << rule;
    EXPECT_EQ(plain.lo, 1.0);
    EXPECT_GT(fixed.lo, 0.3) << rule;
    EXPECT_LT(fixed.hi, 2.5) << rule;
    pdtest::report(std::string("patch test, rule ") + rule +
                   format(": ghost force / free-edge force %.3g uncorrected, %.3g corrected "
                          "(bond factors %.3g to %.3g); momentum %.2g",
                          plain.ghost, fixed.ghost, fixed.lo, fixed.hi, fixed.momentum));
  }
}

namespace {

// a one-level 2D plate (1 mm cells, m = 3: horizon 3 mm) pulled by a smooth displacement
// that breaks bonds where it stretches most
std::string one_level_plate(const std::string &pair_coeff_horizon)
{
  return box(0.03) + R"(
pd/graded 1 0.001 m 3 density 2440 thickness 0.001 region box
pair_style pd/bond model plane/stress thickness 0.001
pair_coeff 1 1 72e9 3.8 )" +
         pair_coeff_horizon + R"(
run 0
variable ux atom x+4e-4*x*x/0.03
variable uy atom y-1e-4*y*x/0.03
set group all x v_ux
set group all y v_uy
run 0
)";
}

}    // namespace

// the nodes' horizons (3 mm) differ from pair_coeff's (2 mm): every bond gets c and s0 of
// 3 mm from those of 2 mm, which is pair_coeff at 3 mm on the same nodes (breaking too)
TEST(PairPDGraded, NodeHorizonsScaleTheBondsFromThePairCoeffHorizon)
{
  LAMMPS *graded = pdtest::open_lammps();
  run(graded, one_level_plate("0.002"));
  LAMMPS *plain = pdtest::open_lammps();
  run(plain, one_level_plate("0.003"));
  const double broken = evaluate(plain, "f_PD_FAMILY[2]");
  EXPECT_GT(broken, 100.0);
  EXPECT_EQ(evaluate(graded, "f_PD_FAMILY[2]"), broken);
  EXPECT_EQ(evaluate(graded, "f_PD_FAMILY[1]"), evaluate(plain, "f_PD_FAMILY[1]"));
  const double diff =
      pdtest::max_relative_difference(pdtest::forces(plain), pdtest::forces(graded));
  EXPECT_LT(diff, 1.0e-12);
  EXPECT_NEAR(evaluate(graded, "pe") / evaluate(plain, "pe"), 1.0, 1.0e-12);
  pdtest::report(format("horizon 3 mm on nodes, 2 mm in pair_coeff: %g bonds broken as at 3 mm, "
                        "forces within %.2g",
                        broken, diff));
  pdtest::close_lammps(graded);
  pdtest::close_lammps(plain);
}

namespace {
double stable_step(const std::string &nodes)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, box(0.08) + nodes + R"(
pair_style pd/bond model plane/stress thickness 0.001
pair_coeff 1 1 72e9 3.8 0.003
run 0
)");
  const double dt = evaluate(lmp, "f_PD_FAMILY[3]");
  pdtest::close_lammps(lmp);
  return dt;
}
}    // namespace

// the finest nodes set the stable time step: the graded strip's is that of the uniform
// fine strip (within the few per cent its interface nodes add), half the coarse one's
TEST(PairPDGraded, FinestNodesSetTheStableTimeStep)
{
  const double graded = stable_step(kStripNodes);
  const double fine =
      stable_step("pd/graded 1 0.001 m 3 density 2440 thickness 0.001 region box\n");
  const double coarse =
      stable_step("pd/graded 1 0.002 m 3 density 2440 thickness 0.001 region box\n");
  EXPECT_LE(graded, 1.0001 * fine);
  EXPECT_GT(graded, 0.8 * fine);
  EXPECT_GT(coarse, 1.8 * graded);
  pdtest::report(format("stable time step: graded %.4g s, uniform fine %.4g s, uniform coarse "
                        "%.4g s",
                        graded, fine, coarse));
}

// a graded strip stretched until bonds break: the run continued from a restart file is the
// run continued in memory, bit for bit
TEST(PairPDGraded, RestartContinuesBitForBit)
{
  const std::string file = "test_pair_pd_graded_" + std::to_string(getpid()) + ".restart";
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kStrip +
               "pair_style pd/bond model plane/stress thickness 0.001\npair_coeff 1 1 72e9 3.8 "
               "0.003\n" +
               kStretch + "write_restart " + file + "\nrun 150\n");
  const auto x_memory = pdtest::positions(lmp);
  const double broken = evaluate(lmp, "f_PD_FAMILY[2]");
  pdtest::close_lammps(lmp);
  EXPECT_GT(broken, 50.0);

  LAMMPS *again = pdtest::open_lammps();
  const std::string forgot =
      pdtest::error_of(again, "read_restart " + file + "\nfix nve all nve\nrun 1");
  EXPECT_NE(forgot.find("were built on a graded node set, but the per-node horizons of "
                        "pd/graded are gone"),
            std::string::npos)
      << forgot;
  pdtest::close_lammps(again);
  LAMMPS *restarted = pdtest::open_lammps();
  run(restarted, "read_restart " + file +
                     "\nfix PD_GRADED all property/atom d_pd_dx d_pd_delta i_pd_level ghost "
                     "yes\nfix nve all nve\nrun 150\n");
  std::remove(file.c_str());
  EXPECT_EQ(pdtest::positions(restarted), x_memory);
  EXPECT_EQ(evaluate(restarted, "f_PD_FAMILY[2]"), broken);
  pdtest::report(format("graded restart: %g bonds broken, positions equal", broken));
  pdtest::close_lammps(restarted);
}

// without the correction a graded set's bonds fit the table, whose entries hold the
// partner's volume and the bond's critical stretch: the run is the run with the values
// stored per bond, bit for bit, breaking included, and it restarts exactly
TEST(PairPDGraded, TableStorageRunsAsPerBondStorageAndRestarts)
{
  const std::string file = "test_pair_pd_graded_table_" + std::to_string(getpid()) + ".restart";
  auto pair = [](const char *storage) {
    return std::string("pair_style pd/bond model plane/stress thickness 0.001 patch no storage ") +
           storage + "\npair_coeff 1 1 72e9 3.8 0.003\n";
  };
  LAMMPS *table = pdtest::open_lammps();
  run(table, kStrip + pair("table") + kStretch + "write_restart " + file + "\nrun 150\n");
  EXPECT_TRUE(FixPDFamily::find(table->modify)->table_storage());
  const auto x_table = pdtest::positions(table);
  const double broken = evaluate(table, "f_PD_FAMILY[2]");
  pdtest::close_lammps(table);
  EXPECT_GT(broken, 50.0);

  LAMMPS *direct = pdtest::open_lammps();
  run(direct, kStrip + pair("bond") + kStretch + "run 150\n");
  EXPECT_FALSE(FixPDFamily::find(direct->modify)->table_storage());
  EXPECT_EQ(pdtest::positions(direct), x_table);
  EXPECT_EQ(evaluate(direct, "f_PD_FAMILY[2]"), broken);
  pdtest::close_lammps(direct);

  // a set command that changes volumes after the build: the table's partner volumes are
  // not used any more, the bonds read the nodes' (as with the values stored per bond)
  const std::string changed = "region left block INF 0.02 INF INF INF INF units box\n"
                              "set region left volume 4.2e-9\nrun 100\n";
  LAMMPS *table_set = pdtest::open_lammps();
  run(table_set, kStrip + pair("table") + kStretch + changed);
  LAMMPS *direct_set = pdtest::open_lammps();
  run(direct_set, kStrip + pair("bond") + kStretch + changed);
  LAMMPS *unchanged = pdtest::open_lammps();
  run(unchanged, kStrip + pair("table") + kStretch + "run 100\n");
  EXPECT_EQ(pdtest::positions(table_set), pdtest::positions(direct_set));
  EXPECT_NE(pdtest::positions(table_set), pdtest::positions(unchanged));
  pdtest::close_lammps(table_set);
  pdtest::close_lammps(direct_set);
  pdtest::close_lammps(unchanged);

  LAMMPS *restarted = pdtest::open_lammps();
  run(restarted, "read_restart " + file +
                     "\nfix PD_GRADED all property/atom d_pd_dx d_pd_delta i_pd_level ghost "
                     "yes\nfix nve all nve\nrun 150\n");
  std::remove(file.c_str());
  EXPECT_TRUE(FixPDFamily::find(restarted->modify)->table_storage());
  EXPECT_EQ(pdtest::positions(restarted), x_table);
  pdtest::report(format("graded, patch no: table and per-bond storage %g bonds broken, "
                        "positions equal, restart equal",
                        broken));
  pdtest::close_lammps(restarted);
}

// 3D: a free 48 x 24 x 24 mm block, 2 mm cells (horizon 6 mm) for x < 24 mm and 1 mm beyond;
// every node of the interface is within two coarse horizons of a free face, the held nodes
// are told from those a face cuts by the probes
const char *const kBlock3D = R"(
units si
boundary s s s
atom_style peri
atom_modify map array
region box block 0 0.048 0 0.024 0 0.024 units box
create_box 1 box
pd/graded 1 0.002 m 3 density 2440 region box zone 1 0.024 INF EDGE EDGE EDGE EDGE
)";

TEST(PairPDGraded, PatchTestIn3DOnAFreeBlock)
{
  auto ghost = [](bool corrected, double &lo, double &hi) {
    return ghost_ratio(std::string(kBlock3D) + "pair_style pd/bond patch " +
                           (corrected ? "yes" : "no") + "\npair_coeff 1 1 72e9 3.8 0.003\n",
                       3,
                       "(x>0.008001)*(x<0.040001)*(y>0.008)*(y<0.0160001)*(z>0.008)*(z<0.0160001)",
                       "1", lo, hi);
  };

  double lo, hi;
  const double plain = ghost(false, lo, hi);
  const double fixed = ghost(true, lo, hi);
  EXPECT_GT(plain, 0.1);
  EXPECT_LT(fixed, 1.0e-5);
  EXPECT_GT(lo, 0.4);
  EXPECT_LT(hi, 2.0);
  pdtest::report(format("3D patch test, mean rule: ghost force / free-face force %.3g "
                        "uncorrected, %.3g corrected (bond factors %.3g to %.3g)",
                        plain, fixed, lo, hi));
}

// a bond between two horizons is stored on the node of the smaller: the coarse nodes next
// to the fine half store no more bonds than coarse nodes far from it (the half of their
// coarse family), and every node's family still counts each of its bonds once
TEST(PairPDGraded, BondsBetweenTwoHorizonsAreStoredOnTheFinerNode)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, std::string(kBlock3D) + R"lmp(
pair_style pd/bond
pair_coeff 1 1 72e9 3.8 0.003
compute stored all pd/bonds/atom
compute family all pd/bonds/atom count family
compute dx all property/atom d_pd_dx
variable coarse atom "c_dx > 0.0015"
variable far atom "v_coarse*(x < 0.012)"
variable cs atom c_stored*v_coarse
variable fs atom c_stored*v_far
variable fine_s atom c_stored*(1-v_coarse)
compute most all reduce max v_cs v_fs v_fine_s
compute sums all reduce sum c_stored c_family
thermo_style custom step c_most[1] c_most[2] c_most[3] c_sums[1] c_sums[2]
run 0
)lmp");
  const double coarse_most = evaluate(lmp, "c_most[1]");
  const double far_most = evaluate(lmp, "c_most[2]");
  const double fine_most = evaluate(lmp, "c_most[3]");
  EXPECT_GT(far_most, 10.0);
  EXPECT_EQ(coarse_most, far_most);
  EXPECT_EQ(2.0 * evaluate(lmp, "c_sums[1]"), evaluate(lmp, "c_sums[2]"));
  pdtest::report(format("bonds stored per node: at most %g on coarse nodes (%g far from the "
                        "fine half), %g on fine nodes",
                        coarse_most, far_most, fine_most));
  pdtest::close_lammps(lmp);
}

namespace {

// a right-going P-wave pulse (Gaussian displacement exp(-(x - x0)^2 / s^2), s = lambda/4,
// lambda = 10 horizons of the fine spacing h = 1 mm, m = 3) launched at x0 = 2 lambda in
// the fine part x < 120 mm of a strip
// 216 x 16 mm, periodic along y, whose part beyond is 2x coarser (or, uniform, not); the
// velocities of the fine nodes farther than lambda from the change by reference position,
// once the pulse's centre is lambda past the change, with the launch's kinetic energy (as
// tools/graded_waves measures it, there with the bonds' energy too)
struct Pulse {
  std::map<std::pair<long, long>, std::vector<double>> v;    // by x0, y0 in um
  double launch_ke = 0.0;
};

Pulse pulse(const std::string &zone_and_patch, double width = 0.016)
{
  const std::string zone = zone_and_patch.substr(0, zone_and_patch.find('|'));
  const std::string patch = zone_and_patch.substr(zone_and_patch.find('|') + 1);
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, R"(
units si
dimension 2
boundary s p p
atom_style peri
atom_modify map array
region box block 0 0.216 0 )" +
               format("%g", width) + R"( -0.001 0.001 units box
create_box 1 box
)" + zone + "\npair_style pd/bond model plane/stress thickness 0.002 patch " +
               patch +
               R"(
pair_coeff 1 1 72e9 1e6 0.003
run 0
variable c equal sqrt(72e9/(2440*(1-1/9)))
variable lam equal 0.03
variable x0 equal 0.06
variable s equal 0.25*v_lam
variable g atom exp(-(((x-v_x0)/v_s)^2))
variable ux atom x+1e-6*v_g
variable vx atom 2e-6*v_c*(x-v_x0)/(v_s*v_s)*v_g
set group all x v_ux
velocity all set v_vx 0 0
compute ke all ke/atom
compute ket all reduce sum c_ke
thermo_style custom step c_ket
run 0
variable ke0 equal c_ket
)");
  Pulse p;
  p.launch_ke = evaluate(lmp, "c_ket");
  run(lmp, "fix nve all nve\ntimestep $(0.5*f_PD_FAMILY[3])\nrun $(ceil(3*v_lam/v_c/dt))");
  const auto x0 = pdtest::reference_positions(lmp);
  const auto vel = pdtest::velocities(lmp);
  for (const auto &kv : x0)
    if (kv.second[0] < 0.09)
      p.v[{std::lround(kv.second[0] * 1e6), std::lround(kv.second[1] * 1e6)}] = vel.at(kv.first);
  pdtest::close_lammps(lmp);
  return p;
}

// kinetic energy of the difference of two fields over the fine part, against the launch's
double reflected_share(const Pulse &graded, const Pulse &uniform)
{
  double dv2 = 0.0;
  for (const auto &kv : uniform.v) {
    const auto &g = graded.v.at(kv.first);
    for (int d = 0; d < 2; d++) dv2 += std::pow(g[d] - kv.second[d], 2);
  }
  // ke/atom is 1/2 rho v^2 per node (a density): over the fine nodes, of equal volumes, the
  // same sum as the launch's, which lies in the fine part
  return 0.5 * 2440.0 * dv2 / graded.launch_ke;
}

}    // namespace

// a pulse of 10 horizons crossing from the fine part into a 2x or 4x coarser one: the mean
// rule reflects tenths of a per cent of its energy (2x) or more without the correction and
// a few hundredths with it (tools/graded_waves' strips: 0.19 % and 0.007 % at 2x, 1.5 % and
// 0.021 % at 4x)
TEST(PairPDGraded, PulseReflectedAtAFineToCoarseChange)
{
  const std::string fine = "pd/graded 1 0.002 m 3 density 2440 thickness 0.002 region box zone 1 "
                           "EDGE 0.12 EDGE EDGE";
  const Pulse uniform = pulse("pd/graded 1 0.001 m 3 density 2440 thickness 0.002 region box|yes");
  const double plain = reflected_share(pulse(fine + "|no"), uniform);
  const double fixed = reflected_share(pulse(fine + "|yes"), uniform);
  EXPECT_GT(plain, 1e-3);
  EXPECT_LT(fixed, 2e-4);
  pdtest::report(format("pulse of 10 horizons, fine to 2x coarser: reflected %.3g %% of its "
                        "energy uncorrected, %.3g %% corrected",
                        100 * plain, 100 * fixed));
  // 4x in one step (a strip 32 mm wide: the coarse horizon is 12 mm); below 1 % corrected
  const std::string fine4 = "pd/graded 1 0.004 m 3 density 2440 thickness 0.002 region box zone 1 "
                            "EDGE 0.12 EDGE EDGE zone 2 EDGE 0.12 EDGE EDGE";
  const Pulse uniform4 =
      pulse("pd/graded 1 0.001 m 3 density 2440 thickness 0.002 region box|yes", 0.032);
  const double plain4 = reflected_share(pulse(fine4 + "|no", 0.032), uniform4);
  const double fixed4 = reflected_share(pulse(fine4 + "|yes", 0.032), uniform4);
  EXPECT_GT(plain4, 5e-3);
  EXPECT_LT(fixed4, 1e-3);
  pdtest::report(format("pulse of 10 horizons, fine to 4x coarser: reflected %.3g %% of its "
                        "energy uncorrected, %.3g %% corrected",
                        100 * plain4, 100 * fixed4));
}

// two materials across the strip (glass for y < 20 mm, polycarbonate above) and the change
// of resolution at x = 40 mm: the nodes whose families span both materials are not held (the
// contrast of the micromoduli gives them a moment of their own), so the correction stays
// bounded and still cancels the ghost forces of the change away from the material interface
TEST(PairPDGraded, PatchTestAcrossAChangeOfResolutionInABimaterialStrip)
{
  auto ghost = [](bool corrected, double &lo, double &hi) {
    return ghost_ratio(box(0.08, 2, 0.04) + R"(
pd/graded 1 0.002 m 3 density 2440 thickness 0.001 body 0 0.08 0 0.02 zone 1 0.04 INF EDGE EDGE
pd/graded 2 0.002 m 3 density 1200 thickness 0.001 body 0 0.08 0.02 0.04 zone 1 0.04 INF EDGE EDGE
pair_style pd/bond model plane/stress thickness 0.001 patch )" +
                           std::string(corrected ? "yes" : "no") +
                           "\npair_coeff 1 1 72e9 3.8 0.003\npair_coeff 2 2 2.4e9 2000 0.003\n",
                       2, "(abs(x-0.04)<0.008)*(y>0.007)*(y<0.013)", "type==1", lo, hi);
  };

  double lo, hi;
  const double plain = ghost(false, lo, hi);
  const double fixed = ghost(true, lo, hi);
  EXPECT_GT(lo, 0.3);
  EXPECT_LT(hi, 2.5);
  EXPECT_GT(plain, 0.1);
  EXPECT_LT(fixed, 1.0e-5);
  pdtest::report(format("bimaterial strip: ghost force near the change / free-edge force %.3g "
                        "uncorrected, %.3g corrected (bond factors %.3g to %.3g)",
                        plain, fixed, lo, hi));
}
