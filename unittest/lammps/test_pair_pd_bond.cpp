/* pair pd/bond through LAMMPS: two-node forces and energies against hand values, the
   breaking rule, bulk strain energy against the classical value, NVE energy
   conservation, peri/pmb compatibility, restart round trip, and the plugin. */

#include "colliding_plates.h"
#include "deformed_block.h"
#include "lmp_fixture.h"

#include "core/material.h"
#include "core/partial_volume.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::kPi;

using pdtest::run;

namespace {

class PDBond : public ::testing::Test {
 protected:
  LAMMPS *lmp = nullptr;
  void SetUp() override { lmp = pdtest::open_lammps(); }
  void TearDown() override { pdtest::close_lammps(lmp); }
  double broken() { return evaluate(lmp, "f_PD_FAMILY[2]"); }
};

// two nodes on the x axis, bond length r0 = 0.8 delta, different volumes
const char *kTwoNodes = R"(
units si
dimension 3
boundary f f f
atom_style peri
atom_modify map array
region box block -1 2 -1 1 -1 1 units box
create_box 1 box
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 0.8 0.0 0.0 units box
set atom 1 volume 0.002
set atom 2 volume 0.003
set group all density 1000.0
pair_style pd/bond volume full
pair_coeff * * raw 5.0e4 1.0 0.01
thermo_style custom step pe f_PD_FAMILY[1] f_PD_FAMILY[2]
run 0
)";

}    // namespace

TEST_F(PDBond, TwoNodeForceAndEnergyMatchHandValues)
{
  run(lmp, kTwoNodes);
  ASSERT_EQ(evaluate(lmp, "f_PD_FAMILY[1]"), 1.0);
  const double c = 5.0e4, r0 = 0.8, v1 = 0.002, v2 = 0.003;
  const double s = 0.004;    // stretch below s0 = 0.01
  run(lmp, "displace_atoms all move 0 0 0 units box");
  run(lmp, "group two id 2\ndisplace_atoms two move " + std::to_string(s * r0) +
               " 0 0 units box\nrun 0");
  auto f = pdtest::forces(lmp);
  // force density on node 1 pulls it towards node 2: + c s V2; node 2: - c s V1
  EXPECT_NEAR(f[1][0], c * s * v2, 1e-12 * c * s * v2);
  EXPECT_NEAR(f[2][0], -c * s * v1, 1e-12 * c * s * v1);
  EXPECT_DOUBLE_EQ(f[1][1], 0.0);
  EXPECT_DOUBLE_EQ(f[2][2], 0.0);
  // W_i = 1/2 omega V_j with omega = c s^2 r0 / 2; pe = W_1 + W_2
  const double omega = 0.5 * c * s * s * r0;
  EXPECT_NEAR(evaluate(lmp, "pe"), 0.5 * omega * (v1 + v2), 1e-12 * omega * (v1 + v2));
  // the energy is the potential of the force: dE/d(x2) summed over volumes
  // (V1 f1 = -V2 f2 = dPi/dx with Pi = omega V1 V2)
  EXPECT_NEAR(v1 * f[1][0], -v2 * f[2][0], 1e-12 * std::fabs(v1 * f[1][0]));
  EXPECT_NEAR(v1 * f[1][0], c * s * v1 * v2, 1e-12 * c * s * v1 * v2);
}

TEST_F(PDBond, BondBreaksExactlyAboveCriticalStretchAndStaysBroken)
{
  run(lmp, kTwoNodes);
  const double r0 = 0.8, s0 = 0.01;
  run(lmp, "group two id 2");
  // just below s0: intact and loaded
  run(lmp, "displace_atoms two move " + std::to_string(0.999 * s0 * r0) + " 0 0 units box\nrun 0");
  EXPECT_EQ(broken(), 0.0);
  EXPECT_GT(pdtest::forces(lmp)[1][0], 0.0);
  // just above s0: broken, no force in the very step it exceeds s0
  run(lmp, "displace_atoms two move " + std::to_string(0.002 * s0 * r0) + " 0 0 units box\nrun 0");
  EXPECT_EQ(broken(), 1.0);
  EXPECT_EQ(pdtest::forces(lmp)[1][0], 0.0);
  // back to a small stretch: irreversibly broken
  run(lmp, "displace_atoms two move " + std::to_string(-0.9 * s0 * r0) + " 0 0 units box\nrun 0");
  EXPECT_EQ(broken(), 1.0);
  EXPECT_EQ(pdtest::forces(lmp)[1][0], 0.0);
  EXPECT_EQ(evaluate(lmp, "pe"), 0.0);
}

// non-uniform nodes: each node's spacing comes from its own volume (2D: sqrt(V/h)), and a
// bond uses the mean of its two nodes' spacings in the partial-volume rule
TEST_F(PDBond, PartialVolumeUsesTheMeanSpacingOfTheTwoNodes)
{
  run(lmp, R"(
units si
dimension 2
boundary f f p
atom_style peri
atom_modify map array
region box block -1 2 -1 1 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 0.85 0.0 0.0 units box
set atom 1 volume 0.04
set atom 2 volume 0.09
set group all density 1000.0
pair_style pd/bond volume hhb
pair_coeff * * raw 5.0e4 0.8 0.5
run 0
group two id 2
displace_atoms two move 0.0034 0 0 units box
run 0
)");
  // spacings 0.2 and 0.3, mean 0.25: hhb weight (delta + dx/2 - r0)/dx = 0.3 (a single
  // node's spacing would give 0.25 or 1/3)
  const double c = 5.0e4, s = 0.004, w = 0.3, v1 = 0.04, v2 = 0.09;
  auto f = pdtest::forces(lmp);
  EXPECT_NEAR(f[1][0], c * s * w * v2, 1e-9 * c * s * w * v2);
  EXPECT_NEAR(f[2][0], -c * s * w * v1, 1e-9 * c * s * w * v1);
}

TEST_F(PDBond, NoFailGroupKeepsBondIntact)
{
  run(lmp, kTwoNodes);
  run(lmp, "group one id 1\nfix keep one pd/nofail\ngroup two id 2");
  run(lmp, "displace_atoms two move " + std::to_string(0.05 * 0.8) + " 0 0 units box\nrun 0");
  EXPECT_EQ(broken(), 0.0);
  EXPECT_NEAR(pdtest::forces(lmp)[1][0], 5.0e4 * 0.05 * 0.003, 1e-9);
}

// the pre-crack cuts exactly the bonds whose segment crosses it
TEST_F(PDBond, PrecrackCutsExactlyTheCrossingBonds)
{
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 1.0 origin 0.5 0.5 0
region plate block 0 20 0 10 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0
set group all density 1.0
pair_style pd/bond volume full
pair_coeff * * 1.0e6 1.0 3.0
fix crack all pd/precrack segment 0.0 5.0 10.0 5.0
compute dmg all pd/damage/atom
compute bonds all pd/bonds
variable d atom c_dmg
compute dsum all reduce sum v_d
compute dmax all reduce max c_dmg
thermo_style custom step c_bonds[2] c_dmax c_dsum
run 0
)");
  // independent count over the grid: bond (i,j), |xi| <= 3, crossing y = 5 at 0 <= x <= 10
  int expected = 0;
  for (int a = 0; a < 200; a++)
    for (int b = a + 1; b < 200; b++) {
      const double xa = a % 20 + 0.5, ya = a / 20 + 0.5, xb = b % 20 + 0.5, yb = b / 20 + 0.5;
      if ((xb - xa) * (xb - xa) + (yb - ya) * (yb - ya) > 9.0 * (1 + 1e-10)) continue;
      if ((ya - 5.0) * (yb - 5.0) >= 0.0) continue;
      const double xc = xa + (5.0 - ya) / (yb - ya) * (xb - xa);
      if (xc >= 0.0 && xc <= 10.0) expected++;
    }
  EXPECT_GT(expected, 100);
  EXPECT_EQ(pdtest::compute_vector(lmp, "bonds", 2), expected);
  EXPECT_EQ(evaluate(lmp, "c_bonds[2]"), expected);
  // the stable step of the intact bonds: the crack only softens nodes beside it, the
  // bound is set in the bulk, so it equals the one of the reference families
  const double dt_all = evaluate(lmp, "f_PD_FAMILY[3]");
  EXPECT_GT(dt_all, 0.0);
  EXPECT_NEAR(pdtest::compute_vector(lmp, "bonds", 4), dt_all, 1e-12 * dt_all);
  // the per-atom damage feeds atom-style variables and reductions
  EXPECT_GT(evaluate(lmp, "c_dmax"), 0.2);
  EXPECT_GT(evaluate(lmp, "c_dsum"), 0.0);
  // damage: nodes far from the crack are intact, nodes next to it are damaged
  const auto x0 = pdtest::reference_positions(lmp);
  const auto dmg = pdtest::per_atom_compute(lmp, "dmg");
  for (const auto &kv : x0) {
    const double x = kv.second[0], y = kv.second[1];
    if (x > 13.5 || std::fabs(y - 5.0) > 3.0) EXPECT_EQ(dmg.at(kv.first), 0.0);
    if (x < 9.0 && std::fabs(y - 5.0) < 1.0) EXPECT_GT(dmg.at(kv.first), 0.2);
  }
}

// compute pd/energy/atom recomputes W_i from the bonds: it must equal the energy the pair
// tallies per node (compute pe/atom), and sum to thermo pe
TEST_F(PDBond, EnergyAtomEqualsPairTallyPerNode)
{
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 20 0 12 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond kernel conical
pair_coeff * * 72.0e9 1.0e6 0.003
run 0
variable ux atom 1.0e-6*sin(x/0.004)*y/0.012
variable uy atom 2.0e-6*cos(y/0.003)
displace_atoms all move v_ux v_uy 0 units box
compute w all pd/energy/atom
compute pea all pe/atom pair
compute wsum all reduce sum c_w
thermo_style custom step pe c_wsum
run 0
)");
  const auto w = pdtest::per_atom_compute(lmp, "w");
  const auto pea = pdtest::per_atom_compute(lmp, "pea");
  double worst = 0.0, scale = 0.0;
  for (const auto &kv : w) {
    worst = std::max(worst, std::fabs(kv.second - pea.at(kv.first)));
    scale = std::max(scale, std::fabs(kv.second));
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-12 * scale);
  EXPECT_NEAR(evaluate(lmp, "c_wsum"), evaluate(lmp, "pe"), 1e-12 * evaluate(lmp, "pe"));
}

/* ----------------------------------------------------------------------
   bulk strain energy density under isotropic strain: periodic grid, every node bulk
------------------------------------------------------------------------- */

namespace {
// W_PD / W_classical per node, from thermo pe over the node count
double bulk_energy_ratio(LAMMPS *lmp, int dim, int m, const char *rule, const char *kernel)
{
  const double dx = 1.0e-3, E = 72.0e9, G0 = 3.8, eps = 1.0e-4;
  const double delta = m * dx;
  const int n = 2 * (m + 2) + 1;    // periodic length > 2 (delta + dx/2)
  std::string cmds = "units si\nboundary p p p\natom_style peri\natom_modify map array\n";
  if (dim == 2) {
    cmds += "dimension 2\n" + format("lattice sq %g origin 0.5 0.5 0\n", dx);
    cmds += format("region box block 0 %g 0 %g -0.5 0.5\n", n, n);
  } else {
    cmds += format("lattice sc %g origin 0.5 0.5 0.5\n", dx);
    cmds += format("region box block 0 %g 0 %g 0 %g\n", n, n, n);
  }
  cmds += "create_box 1 box\ncreate_atoms 1 box\n";
  cmds += format("set group all volume %.17g\n", dim == 2 ? dx * dx : dx * dx * dx);
  cmds += "set group all density 2440\n";
  cmds += std::string("pair_style pd/bond volume ") + rule + " kernel " + kernel + "\n";
  cmds += format("pair_coeff * * %.17g %.17g %.17g\n", E, G0, delta);
  cmds += "thermo_style custom step pe\nrun 0\n";
  const double scale = 1.0 + eps;
  if (dim == 2)
    cmds += format("change_box all x scale %.17g y scale %.17g remap\n", scale, scale);
  else
    cmds += format("change_box all x scale %.17g y scale %.17g z scale %.17g remap\n", scale, scale,
                   scale);
  cmds += "run 0\n";
  run(lmp, cmds);
  const double natoms = evaluate(lmp, "count(all)");
  const auto model = dim == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
  return evaluate(lmp, "pe") / natoms / pdfrac::classical_isotropic_energy(model, E, eps);
}
}    // namespace

// reference (2D plane stress, pd-reference.md section 1): m = 3 constant full 1.041,
// hhb 1.020; m = 4 constant full 0.962, hhb 1.013; conical m = 3 0.957 / 0.942,
// m = 4 0.985 / 0.976. Tolerance 0.005 on the ratio (the values are quoted to 3 digits).
struct BulkReference {
  int m;
  const char *rule, *kernel;
  double ratio;
};

class BulkEnergy2D : public ::testing::TestWithParam<BulkReference> {};

TEST_P(BulkEnergy2D, MatchesReferenceRatio)
{
  const auto ref = GetParam();
  LAMMPS *lmp = pdtest::open_lammps();
  const double ratio = bulk_energy_ratio(lmp, 2, ref.m, ref.rule, ref.kernel);
  pdtest::close_lammps(lmp);
  EXPECT_NEAR(ratio, ref.ratio, 0.005) << "m=" << ref.m << " " << ref.rule << " " << ref.kernel;
}

INSTANTIATE_TEST_SUITE_P(Reference, BulkEnergy2D,
                         ::testing::Values(BulkReference{3, "full", "constant", 1.041},
                                           BulkReference{3, "hhb", "constant", 1.020},
                                           BulkReference{4, "full", "constant", 0.962},
                                           BulkReference{4, "hhb", "constant", 1.013},
                                           BulkReference{3, "full", "conical", 0.957},
                                           BulkReference{3, "hhb", "conical", 0.942},
                                           BulkReference{4, "full", "conical", 0.985},
                                           BulkReference{4, "hhb", "conical", 0.976}),
                         [](const ::testing::TestParamInfo<BulkReference> &info) {
                           return std::string("m") + std::to_string(info.param.m) + "_" +
                                  info.param.rule + "_" + info.param.kernel;
                         });

// 3D: no published ratio to compare with, so the package's W is checked against the
// lattice sum of the same discrete model done here, and against classical within 15 %
TEST(BulkEnergy3D, MatchesLatticeSumAndClassical)
{
  for (const char *rule : {"full", "hhb"}) {
    for (int m : {3, 4}) {
      LAMMPS *lmp = pdtest::open_lammps();
      const double ratio = bulk_energy_ratio(lmp, 3, m, rule, "constant");
      pdtest::close_lammps(lmp);
      pdfrac::VolumeRule vr;
      ASSERT_TRUE(pdfrac::parse_volume_rule(rule, vr));
      // W / eps^2 = sum_j 1/4 c |xi| w_j V with c = 18 k / (pi delta^4), k = 2E/3
      const double dx = 1.0, delta = m * dx, E = 1.0;
      const double c = 18.0 * (2.0 * E / 3.0) / (kPi * std::pow(delta, 4));
      double w = 0.0;
      for (int i = -m - 1; i <= m + 1; i++)
        for (int j = -m - 1; j <= m + 1; j++)
          for (int k = -m - 1; k <= m + 1; k++) {
            if (!i && !j && !k) continue;
            const double r = dx * std::sqrt(double(i * i + j * j + k * k));
            w += 0.25 * c * r * pdfrac::volume_fraction(vr, r, delta, dx) * dx * dx * dx;
          }
      const double lattice_ratio =
          w / pdfrac::classical_isotropic_energy(pdfrac::Model::ThreeD, E, 1.0);
      EXPECT_NEAR(ratio, lattice_ratio, 1e-9) << rule << " m=" << m;
      // full volumes overestimate W at small m (1.12 for m = 3)
      EXPECT_NEAR(ratio, 1.0, 0.15) << rule << " m=" << m;
    }
  }
}

/* ----------------------------------------------------------------------
   NVE: a free elastic plate vibrating in its own modes, no breaking
------------------------------------------------------------------------- */

namespace {
// max |E(t) - E(0)| / E(0) of a free plate vibrating from a smooth velocity field
double plate_energy_error(double dt, int steps, double &broken, double &pe_end)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 40 0 20 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
variable vx atom 0.5*sin(PI*x/0.04)*cos(PI*y/0.02)
variable vy atom 0.3*cos(PI*x/0.04)
velocity all set v_vx v_vy 0 units box
fix nve all nve
thermo_style custom step pe ke etotal f_PD_FAMILY[2]
thermo_modify norm no
)");
  run(lmp, "timestep " + format("%.17g", dt) + "\nrun 0");
  const double e0 = evaluate(lmp, "etotal");
  double worst = 0.0;
  const int chunk = steps / 20;
  for (int k = 0; k < 20; k++) {
    run(lmp, "run " + std::to_string(chunk) + " post no");
    worst = std::max(worst, std::fabs(evaluate(lmp, "etotal") - e0));
  }
  broken = evaluate(lmp, "f_PD_FAMILY[2]");
  pe_end = evaluate(lmp, "pe") / e0;
  pdtest::close_lammps(lmp);
  return worst / e0;
}
}    // namespace

// dt = 5e-8 s is 0.27 of the Silling-Askari bound here (1.8e-7 s). Velocity Verlet
// conserves a shadow energy: the error must be small and shrink as dt^2, which a
// non-conservative force (energy inconsistent with the forces) would not do.
TEST(ElasticPlate, ConservesEnergyOver2000StepsWithSecondOrderError)
{
  double broken, pe_share;
  const double err = plate_energy_error(5.0e-8, 2000, broken, pe_share);
  EXPECT_EQ(broken, 0.0);
  EXPECT_GT(pe_share, 0.05) << "kinetic and strain energy must exchange";
  EXPECT_LT(err, 5e-4) << "max |E - E0| / E0 over 2000 steps";
  double broken_half, pe_half;
  const double err_half = plate_energy_error(2.5e-8, 4000, broken_half, pe_half);
  EXPECT_GT(err / err_half, 3.0);
  EXPECT_LT(err / err_half, 5.0);
}

/* ----------------------------------------------------------------------
   compat pmb against LAMMPS's own peri/pmb on identical input
------------------------------------------------------------------------- */


TEST(CompatPMB, ForcesEnergyAndPressureMatchPeriPmb)
{
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  run(pmb,
      pdtest::deformed_block("pair_style peri/pmb\npair_coeff * * 1.6863e22 0.0015001 0.0005 0.0", 0.0002));
  run(pd,
      pdtest::deformed_block("pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.0005",
                  0.0002));
  const auto fa = pdtest::forces(pmb), fb = pdtest::forces(pd);
  ASSERT_EQ(fa.size(), 1000u);
  EXPECT_LT(pdtest::max_relative_difference(fa, fb), 1e-10);
  const double pe = evaluate(pmb, "pe");
  EXPECT_GT(pe, 0.0);
  EXPECT_NEAR(evaluate(pd, "pe"), pe, 1e-10 * pe);
  const double press = evaluate(pmb, "press");
  EXPECT_NEAR(evaluate(pd, "press"), press, 1e-10 * std::fabs(press));
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
}

// a block compressed by 12 %: nearest neighbours come closer than 0.9 of their reference
// distance and peri/pmb's short-range contact acts; compat pmb has it by default
TEST(CompatPMB, ContactForcesMatchPeriPmbUnderCompression)
{
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  LAMMPS *nocontact = pdtest::open_lammps();
  const std::string coeff = "1.6863e22 0.0015001 0.05";
  run(pmb, pdtest::deformed_block("pair_style peri/pmb\npair_coeff * * " + coeff + " 0.0", -0.12));
  run(pd, pdtest::deformed_block("pair_style pd/bond compat pmb\npair_coeff * * raw " + coeff, -0.12));
  run(nocontact,
      pdtest::deformed_block("pair_style pd/bond compat pmb contact none\npair_coeff * * raw " + coeff,
                  -0.12));
  const auto fa = pdtest::forces(pmb), fb = pdtest::forces(pd), fc = pdtest::forces(nocontact);
  EXPECT_LT(pdtest::max_relative_difference(fa, fb), 1e-10);
  // the contact forces are a large part of the total here, so the test sees them
  EXPECT_GT(pdtest::max_relative_difference(fa, fc), 1e-2);
  const double pe = evaluate(pmb, "pe");
  EXPECT_NEAR(evaluate(pd, "pe"), pe, 1e-10 * std::fabs(pe));
  const double press = evaluate(pmb, "press");
  EXPECT_NEAR(evaluate(pd, "press"), press, 1e-10 * std::fabs(press));
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
  pdtest::close_lammps(nocontact);
}

TEST(CompatPMB, TrajectoryWithBreakingMatchesPeriPmb)
{
  // s00 below the imposed stretch: bonds break during the run
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  const std::string tail = "fix nve all nve\ntimestep 1.0e-8\nrun 60\n";
  run(pmb,
      pdtest::deformed_block("pair_style peri/pmb\npair_coeff * * 1.6863e22 0.0015001 0.0004 0.0", 0.0005) +
          "compute dmg all damage/atom\n" + tail);
  run(pd,
      pdtest::deformed_block("pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.0004",
                  0.0005) +
          tail);
  EXPECT_GT(evaluate(pd, "f_PD_FAMILY[2]"), 0.0) << "the test needs broken bonds";
  // peri/pmb's damage/atom: some node damaged iff bonds broke there
  const auto dmg = pdtest::per_atom_compute(pmb, "dmg");
  double maxdmg = 0.0;
  for (const auto &kv : dmg) maxdmg = std::max(maxdmg, kv.second);
  EXPECT_GT(maxdmg, 0.0);
  const auto xa = pdtest::positions(pmb), xb = pdtest::positions(pd);
  const auto fa = pdtest::forces(pmb), fb = pdtest::forces(pd);
  EXPECT_LT(pdtest::max_relative_difference(fa, fb), 1e-9);
  double dx = 0.0;
  for (const auto &kv : xa)
    for (int d = 0; d < 3; d++) dx = std::max(dx, std::fabs(kv.second[d] - xb.at(kv.first)[d]));
  EXPECT_LT(dx, 1e-12);    // metres; the spacing is 5e-4
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
}

/* ----------------------------------------------------------------------
   restart: run 100, write_restart, read_restart, run 100 == run 200
------------------------------------------------------------------------- */

namespace {
const char *kCrackedPlate = R"(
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
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 3.8 0.0015
fix crack all pd/precrack segment 0.0 0.0075 0.015 0.0075
region top block INF INF 29 30 INF INF
region bottom block INF INF 0 1 INF INF
group top region top
group bottom region bottom
region edges block INF INF 3 27 INF INF side out
group edges region edges
timestep 5.0e-8
)";
const char *kLoads = R"(
fix keep edges pd/nofail
fix pull_top top addforce 0.0 4.0e10 0.0
fix pull_bottom bottom addforce 0.0 -4.0e10 0.0
fix nve all nve
compute bonds all pd/bonds
thermo_style custom step pe ke c_bonds[2]
)";
}    // namespace

TEST(Restart, RoundTripKeepsBrokenBondsAndTrajectory)
{
  const std::string file = "pdfrac_test_restart.bin";
  LAMMPS *straight = pdtest::open_lammps();
  run(straight, std::string(kCrackedPlate) + kLoads + "run 200\n");
  const double broken200 = pdtest::compute_vector(straight, "bonds", 2);

  LAMMPS *first = pdtest::open_lammps();
  run(first, std::string(kCrackedPlate) + kLoads + "run 100\nwrite_restart " + file + "\n");
  const double broken100 = pdtest::compute_vector(first, "bonds", 2);
  pdtest::close_lammps(first);

  LAMMPS *second = pdtest::open_lammps();
  run(second, "read_restart " + file + "\n" + "timestep 5.0e-8\n");
  // the families come back from the restart file, broken bonds included
  run(second, std::string(kLoads) + "run 0\n");
  EXPECT_EQ(pdtest::compute_vector(second, "bonds", 2), broken100);
  run(second, "run 100\n");
  EXPECT_GT(broken200, broken100) << "the crack must grow for the test to mean something";
  EXPECT_EQ(pdtest::compute_vector(second, "bonds", 2), broken200);
  const auto xa = pdtest::positions(straight), xb = pdtest::positions(second);
  double dx = 0.0;
  for (const auto &kv : xa)
    for (int d = 0; d < 2; d++) dx = std::max(dx, std::fabs(kv.second[d] - xb.at(kv.first)[d]));
  EXPECT_LT(dx, 1e-14);
  pdtest::close_lammps(straight);
  pdtest::close_lammps(second);
  std::remove(file.c_str());
}

// the no-fail marks are not in the restart file (fix pd/nofail is defined again after
// read_restart); a run without that fix drops them, and says so
TEST(Restart, NoFailMarksDroppedAfterARestartAreReported)
{
  const std::string file = "pdfrac_test_restart_nofail.bin";
  LAMMPS *first = pdtest::open_lammps();
  run(first, std::string(kCrackedPlate) + kLoads + "run 10\nwrite_restart " + file + "\n");
  pdtest::close_lammps(first);
  const char *kLoadsWithoutNofail = R"(
fix pull_top top addforce 0.0 4.0e10 0.0
fix pull_bottom bottom addforce 0.0 -4.0e10 0.0
fix nve all nve
)";
  auto log_of_rerun = [&](const std::string &loads) {
    const std::string logfile = "pdfrac_test_restart_nofail.log";
    LAMMPS *again = pdtest::open_lammps_logged(logfile);
    run(again, "read_restart " + file + "\ntimestep 5.0e-8\n" + loads + "run 0\n");
    pdtest::close_lammps(again);
    std::ifstream in(logfile);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::remove(logfile.c_str());
    return text;
  };
  const std::string without = log_of_rerun(kLoadsWithoutNofail);
  const std::string with = log_of_rerun(kLoads);
  std::remove(file.c_str());
  const auto at = without.find("bonds lose their no-fail mark");
  ASSERT_NE(at, std::string::npos) << without;
  // the edge bands of the plate: 3 node rows at the top and bottom, 60 nodes wide
  size_t begin = at - 1;    // the count before " bonds"
  while (begin > 0 && std::isdigit((unsigned char) without[begin - 1])) begin--;
  const double count = std::stod(without.substr(begin, at - 1 - begin));
  pdtest::report(
      format("without fix pd/nofail after read_restart: %.0f bonds lose their mark", count));
  EXPECT_GT(count, 6.0 * 60.0);
  EXPECT_EQ(with.find("no-fail mark"), std::string::npos) << with;
}

// atoms deleted between runs (delete_atoms ... compress no) take their bonds along: the bonds
// of the others to them are removed, counted as broken and said; nothing else changes (the
// plate at rest stays at rest), and the run goes on
TEST(FixFamily, DeletedAtomsTakeTheirBondsAlong)
{
  const std::string logfile = "pdfrac_test_deleted.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(logfile);
  run(lmp, std::string(kCrackedPlate) + "fix nve all nve\ncompute bonds all pd/bonds\n" +
               "thermo_style custom step pe ke c_bonds[1] c_bonds[2]\nrun 10\n");
  const double total_before = pdtest::compute_vector(lmp, "bonds", 1);
  const double broken_before = pdtest::compute_vector(lmp, "bonds", 2);
  run(lmp, "region hole block 38 42 13 17 INF INF\ndelete_atoms region hole compress no\n"
           "run 10\n");
  const double total_after = pdtest::compute_vector(lmp, "bonds", 1);
  const double broken_after = pdtest::compute_vector(lmp, "bonds", 2);
  const double pe_at_rest = evaluate(lmp, "pe");
  run(lmp, "fix pull_top top addforce 0.0 4.0e10 0.0\n"
           "fix pull_bottom bottom addforce 0.0 -4.0e10 0.0\nrun 100\n");
  const double pe_loaded = evaluate(lmp, "pe");
  pdtest::close_lammps(lmp);
  std::ifstream in(logfile);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(logfile.c_str());
  const auto at = text.find(" bonds to deleted atoms removed");
  ASSERT_NE(at, std::string::npos) << text;
  size_t begin = at;
  while (begin > 0 && std::isdigit((unsigned char) text[begin - 1])) begin--;
  const double said = std::stod(text.substr(begin, at - begin));
  pdtest::report(format("16 atoms deleted: %.0f of their bonds left with them, %.0f bonds of "
                        "the others to them removed; pe at rest %.3g J, after 100 loaded "
                        "steps %.4g J",
                        total_before - total_after, said, pe_at_rest, pe_loaded));
  // a 4 x 4 hole in a family of radius 3.5 spacings: every deleted node has bonds
  EXPECT_GT(total_before - total_after, 16.0);
  EXPECT_GT(said, 16.0);
  EXPECT_EQ(broken_after - broken_before, said);
  // a bond to a stranger at rest would be stretched by spacings
  EXPECT_LT(std::fabs(pe_at_rest), 1e-12);
  EXPECT_TRUE(std::isfinite(pe_loaded));
  EXPECT_GT(pe_loaded, 0.0);
}

/* ----------------------------------------------------------------------
   the stable time step is reported: the log names it at every setup, with a WARNING
   when the time step exceeds it (1.5x here) and none below it (0.9x)
------------------------------------------------------------------------- */

namespace {
std::string run_logged_plate(double dt_factor)
{
  const std::string logfile = "pdfrac_test_dt_" + std::to_string(dt_factor) + ".log";
  LAMMPS *lmp = pdtest::open_lammps_logged(logfile);
  run(lmp, R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 20 0 10 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
fix nve all nve
run 0
)");
  run(lmp, "timestep " + format("%.17g", dt_factor * evaluate(lmp, "f_PD_FAMILY[3]")) + "\nrun 10");
  pdtest::close_lammps(lmp);
  std::ifstream in(logfile);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(logfile.c_str());
  return text;
}
}    // namespace

TEST(StableTimestepReport, WarnsAboveTheBoundOnly)
{
  const std::string above = run_logged_plate(1.5);
  EXPECT_NE(above.find("pd/bond: stable time step (Silling-Askari)"), std::string::npos);
  EXPECT_NE(above.find("WARNING: Pair style pd/bond: timestep"), std::string::npos) << above;
  EXPECT_NE(above.find("by a factor 1.5"), std::string::npos) << above;
  const std::string below = run_logged_plate(0.9);
  EXPECT_NE(below.find("= 0.9 of it"), std::string::npos) << below;
  EXPECT_EQ(below.find("WARNING: Pair style pd/bond"), std::string::npos) << below;
}

// 2D: two glass plates 5 mm apart (more than the horizon: no bonds between them) fly at each
// other at 20 m/s. With contact pmb they touch, rebound and keep their total momentum; no node
// of one passes a node of the other. Without contact they run into each other unhindered.
namespace {
struct Collision {
  double v_left, v_right, p_total, gap_min;
};

Collision collide(const std::string &contact)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, pdtest::colliding_plates(contact) +
               "variable gap equal bound(right,xmin)-bound(left,xmax)\n"
               "thermo_style custom step v_gap\nthermo 40\nrun 0\n");
  Collision c;
  c.gap_min = evaluate(lmp, "v_gap");
  for (int chunk = 0; chunk < 40; chunk++) {
    run(lmp, "run 40 post no");
    c.gap_min = std::min(c.gap_min, evaluate(lmp, "v_gap"));
  }
  c.v_left = evaluate(lmp, "vcm(left,x)");
  c.v_right = evaluate(lmp, "vcm(right,x)");
  c.p_total = evaluate(lmp, "mass(left)*vcm(left,x)+mass(right)*vcm(right,x)") /
              (evaluate(lmp, "mass(left)") * 20.0);
  pdtest::close_lammps(lmp);
  return c;
}
}    // namespace

TEST(Contact, PlatesCollideAndReboundIn2D)
{
  const Collision with = collide(" contact pmb"), without = collide(" contact none");
  pdtest::report(format(
      "2D plates at +-20 m/s, 1600 steps: with contact v = %.4g / %.4g m/s, smallest "
      "gap %.3g m, total momentum %.2g of one plate's; without contact v = %.4g m/s, "
      "gap %.3g m",
      with.v_left, with.v_right, with.gap_min, with.p_total, without.v_left, without.gap_min));
  EXPECT_LT(with.v_left, -5.0) << "the left plate must have rebounded";
  EXPECT_GT(with.v_right, 5.0);
  EXPECT_GT(with.gap_min, 0.0) << "no node may pass the other plate's surface";
  EXPECT_LT(std::fabs(with.p_total), 1e-10);
  EXPECT_GT(without.v_left, 19.0) << "without contact nothing stops the plates";
  EXPECT_LT(without.gap_min, -0.001) << "without contact the plates overlap";
}
