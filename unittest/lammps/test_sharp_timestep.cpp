/* f_PD_FAMILY[4], the sharp stable time step of pair pd/bond (core/spectral_bound.h):
   on a periodic square lattice it is 2 / omega_max of the lattice's own dispersion
   relation, computed here by a sum over the bonds of one node for every wave vector of
   the periodic box (independent of the pair's code but for its c0); and it is the step
   that separates bounded from growing motion: a tiny random displacement stays bounded at
   0.97 of it and grows by orders of magnitude at 1.03 of it. */

#include "lmp_fixture.h"

#include "force.h"
#include "lammps.h"
#include "pair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::report;
using pdtest::run;

namespace {

constexpr int kN = 24;    // nodes per side of the periodic box
constexpr double kDx = 1.0e-3, kDelta = 3.0e-3, kE = 72.0e9, kRho = 2440.0;

std::string lattice_commands()
{
  std::string c = "units si\ndimension 2\nboundary p p p\natom_style peri\natom_modify map array\n";
  c += format("lattice sq %.17g origin 0.5 0.5 0\n", kDx);
  c += format("region box block 0 %g 0 %g -0.5 0.5\n", kN, kN);
  c += "create_box 1 box\ncreate_atoms 1 box\n";
  c += format("set group all volume %.17g\nset group all density %.17g\n", kDx * kDx, kRho);
  // G0 so large that nothing breaks; a run above the Silling-Askari bound is watched by the
  // energy ledger: warn, do not stop, so that the growth can be measured
  c += "pair_style pd/bond kernel constant volume hhb unstable warn\n";
  c += format("pair_coeff * * %.17g 1.0e12 %.17g\n", kE, kDelta);
  c += "neighbor 0.0005 bin\nfix nve all nve\ntimestep 1.0e-9\nthermo_style custom step pe\n";
  return c;
}

// omega_max^2 of the lattice: the largest eigenvalue over the box's wave vectors of
// sum_j c0 w_j V / |xi_j| (1 - cos k.xi_j) e_j e_j^T / rho (one node's bonds)
double lattice_omega2(double c0)
{
  const int reach = (int) std::ceil((kDelta + 0.5 * kDx) / kDx);
  double best = 0.0;
  for (int p = 0; p < kN; p++)
    for (int q = 0; q < kN; q++) {
      const double kx = 2.0 * pdtest::kPi * p / (kN * kDx), ky = 2.0 * pdtest::kPi * q / (kN * kDx);
      double a = 0.0, b = 0.0, d = 0.0;    // the 2x2 matrix [a b; b d]
      for (int i = -reach; i <= reach; i++)
        for (int j = -reach; j <= reach; j++) {
          if (i == 0 && j == 0) continue;
          const double x = i * kDx, y = j * kDx, r = std::sqrt(x * x + y * y);
          const double w = pdtest::hhb_fraction(r, kDelta, kDx);
          if (w <= 0.0) continue;
          const double s = c0 * w * kDx * kDx / r * (1.0 - std::cos(kx * x + ky * y)) / (r * r);
          a += s * x * x;
          b += s * x * y;
          d += s * y * y;
        }
      const double top = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
      best = std::max(best, top / kRho);
    }
  return best;
}

// the largest displacement after `steps` steps at `fraction` of the sharp step, over the
// largest one at the start (a random field of 1e-13 m)
double growth(double fraction, int steps, double &dt_sharp)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, lattice_commands() + "run 0\n");
  dt_sharp = evaluate(lmp, "f_PD_FAMILY[4]");
  run(lmp, "compute u all displace/atom\ncompute umax all reduce max c_u[4]\n"
           "displace_atoms all random 1.0e-13 1.0e-13 0 4711 units box\n"
           "thermo_style custom step pe c_umax\nrun 0\n");
  const double u0 = evaluate(lmp, "c_umax");
  // (thermo invokes the compute at the last step: current when evaluated below)
  run(lmp, format("timestep %.17g\nrun %.0f\n", fraction * dt_sharp, steps));
  const double u1 = evaluate(lmp, "c_umax");
  pdtest::close_lammps(lmp);
  return u1 / u0;
}

}    // namespace

// Tolerance 1e-3 on the step (Lanczos stops when its estimate grows by less than 1e-5 in
// 10 iterations); a wrong mass (rho V against rho), a missing volume factor or the
// Silling-Askari bound itself are off by 30 % or more
TEST(SharpTimestep, IsTheLargestFrequencyOfAPeriodicLattice)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, lattice_commands() + "run 0\n");
  int dim = 0;
  const double c0 = static_cast<double **>(lmp->force->pair->extract("c0", dim))[1][1];
  const double dt = evaluate(lmp, "f_PD_FAMILY[4]");
  const double silling = evaluate(lmp, "f_PD_FAMILY[3]");
  // asked for again: the same value, not a second computation's
  EXPECT_EQ(evaluate(lmp, "f_PD_FAMILY[4]"), dt);
  pdtest::close_lammps(lmp);
  const double exact = 2.0 / std::sqrt(lattice_omega2(c0));
  report(format("periodic square lattice %g x %g, m = 3: sharp step %.6g s, lattice 2/omega_max "
                "%.6g s (ratio - 1 = %.3g), %.4f times the Silling-Askari bound",
                kN, kN, dt, exact, dt / exact - 1.0, dt / silling));
  EXPECT_GE(dt, exact * (1.0 - 1.0e-9)) << "Lanczos approaches omega_max from below";
  EXPECT_LT(dt / exact - 1.0, 1.0e-3);
  // the Silling-Askari bound is sufficient: below the sharp one
  EXPECT_GT(dt / silling, 1.3);
}

TEST(SharpTimestep, SeparatesBoundedFromGrowingMotion)
{
  double dt_a = 0.0, dt_b = 0.0;
  const double below = growth(0.97, 60, dt_a), above = growth(1.03, 60, dt_b);
  report(format("random displacement of 1e-13 m after 60 steps: x %.3g at 0.97 of the sharp "
                "step, x %.3g at 1.03 of it",
                below, above));
  EXPECT_EQ(dt_a, dt_b);
  EXPECT_LT(below, 5.0);
  EXPECT_GT(above, 1.0e4);
}
