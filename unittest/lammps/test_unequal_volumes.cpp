/* Nodes of unequal volume, against hand sums: every other fixture has equal volumes, where
   a node's own volume and its partner's cannot be told apart. Contact (each node's force
   density from the other's volume, so that the forces are opposite), the energy per node
   of compute pd/energy/atom, and the volume-weighted damage of compute pd/damage/atom. */

#include "lmp_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using LAMMPS_NS::LAMMPS;

namespace {

constexpr double kC = 1.0e20;       // raw micromodulus (N/m^6)
constexpr double kDelta = 3.0e-3;   // horizon (m)
constexpr double kS0 = 1.0e-2;      // critical stretch
constexpr double kV[3] = {1.0e-9, 2.7e-9, 0.4e-9};    // node volumes (m^3)

// nodes of IDs 1, 2, 3 at x = x1, x2, x3 on the x axis, volumes kV, 3D
std::string nodes(double x1, double x2, double x3, const std::string &style)
{
  std::string s = "units si\ndimension 3\nboundary f f f\natom_style peri\natom_modify map array\n"
                  "region box block -0.02 0.02 -0.01 0.01 -0.01 0.01\ncreate_box 1 box\n";
  const double x[3] = {x1, x2, x3};
  for (int k = 0; k < 3; k++) {
    s += pdtest::format("create_atoms 1 single %.17g 0 0\n", x[k]);
    s += pdtest::format("set atom %g volume %.17g\n", k + 1, kV[k]);
  }
  s += "set group all density 2440\n" + style;
  s += pdtest::format("pair_coeff 1 1 raw %.17g %.17g %.17g\n", kC, kDelta, kS0);
  s += "neighbor 0.5e-3 bin\nfix 1 all nve\n";
  return s;
}

}    // namespace

// two unbonded nodes pushed closer than their contact distance d = 1.35 x the node
// spacing of the largest volume: f_1 = 15 c V_2 (d - r) / delta, f_2 = 15 c V_1 (d - r) /
// delta, so V_1 f_1 + V_2 f_2 = 0; the energy is 15 c V_1 V_2 (d - r)^2 / (2 delta)
TEST(UnequalVolumes, ContactForcesAreOppositeAndFromThePartnersVolume)
{
  LAMMPS *lmp = pdtest::open_lammps();
  // 1 and 2 too far apart for a bond (cutoff delta + dx / 2 < 5 mm); node 3 bonded to 1 at
  // rest, outside every contact distance
  pdtest::run(lmp, nodes(0.0, 5.0e-3, -1.0e-3, "pair_style pd/bond volume full contact pmb\n") +
                       "run 0\nset atom 2 x 1.0e-3\nrun 0");
  const auto f = pdtest::forces(lmp);
  pdtest::close_lammps(lmp);
  const double d = 1.35 * std::cbrt(kV[1]), r = 1.0e-3;
  const double f1 = -15.0 * kC * kV[1] * (d - r) / kDelta;
  const double f2 = 15.0 * kC * kV[0] * (d - r) / kDelta;
  pdtest::report(pdtest::format("contact f1 %.10g (hand %.10g), f2 %.10g (hand %.10g) N/m^3",
                                f.at(1)[0], f1, f.at(2)[0], f2));
  EXPECT_NEAR(f.at(1)[0] / f1, 1.0, 1e-12);
  EXPECT_NEAR(f.at(2)[0] / f2, 1.0, 1e-12);
  EXPECT_NEAR((kV[0] * f.at(1)[0] + kV[1] * f.at(2)[0]) / (kV[0] * std::fabs(f1)), 0.0, 1e-14);
}

// a bond of nodes 1 and 2 (volume rule full: weight 1) stretched by s: node i holds the
// energy density W_i = c s^2 r0 V_j / 4, and sum_i W_i V_i = c s^2 r0 V_1 V_2 / 2
TEST(UnequalVolumes, EnergyPerNodeIsFromThePartnersVolume)
{
  const double r0 = 1.0e-3, s = 2.0e-3;
  LAMMPS *lmp = pdtest::open_lammps();
  pdtest::run(lmp, nodes(0.0, r0, 15.0e-3, "pair_style pd/bond volume full\n") +
                       "compute e all pd/energy/atom\nrun 0\n" +
                       pdtest::format("set atom 2 x %.17g\nrun 0", r0 * (1.0 + s)));
  const auto w = pdtest::per_atom_compute(lmp, "e");
  const double pe = pdtest::evaluate(lmp, "pe");
  pdtest::close_lammps(lmp);
  const double w1 = 0.25 * kC * s * s * r0 * kV[1], w2 = 0.25 * kC * s * s * r0 * kV[0];
  pdtest::report(pdtest::format("W_1 %.10g (hand %.10g), W_2 %.10g (hand %.10g) J/m^3", w.at(1),
                                w1, w.at(2), w2));
  EXPECT_NEAR(w.at(1) / w1, 1.0, 1e-9);
  EXPECT_NEAR(w.at(2) / w2, 1.0, 1e-9);
  EXPECT_EQ(w.at(3), 0.0);
  EXPECT_NEAR(pe / (w1 + w2), 1.0, 1e-9);
  EXPECT_NEAR((w.at(1) * kV[0] + w.at(2) * kV[1]) / (0.5 * kC * s * s * r0 * kV[0] * kV[1]), 1.0,
              1e-9);
}

// nodes 2, 1, 3 at -1, 0, 1 mm, all bonded; node 3 moved out by 0.05 mm breaks its bonds
// to 1 (5 % stretch) and 2 (2.5 %), s0 = 1 %: each node's damage is the broken share of its
// family volume, V_3 / (V_2 + V_3) for node 1, V_3 / (V_1 + V_3) for node 2, 1 for node 3
TEST(UnequalVolumes, DamageIsTheBrokenShareOfTheFamilyVolume)
{
  LAMMPS *lmp = pdtest::open_lammps();
  pdtest::run(lmp, nodes(0.0, -1.0e-3, 1.0e-3, "pair_style pd/bond volume full\n") +
                       "compute d all pd/damage/atom\nrun 0\nset atom 3 x 1.05e-3\nrun 1");
  const auto d = pdtest::per_atom_compute(lmp, "d");
  pdtest::close_lammps(lmp);
  const double d1 = kV[2] / (kV[1] + kV[2]), d2 = kV[2] / (kV[0] + kV[2]);
  pdtest::report(pdtest::format("damage of nodes 1, 2: %.12g, %.12g (hand %.12g, %.12g)", d.at(1),
                                d.at(2), d1, d2));
  EXPECT_NEAR(d.at(1), d1, 1e-12);
  EXPECT_NEAR(d.at(2), d2, 1e-12);
  EXPECT_NEAR(d.at(3), 1.0, 1e-12);
}
