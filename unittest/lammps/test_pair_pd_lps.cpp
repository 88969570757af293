/* pair_style pd/lps, the linear peridynamic solid: the forces of LAMMPS's peri/lps on the
   same free block (its volume rule and influence function), Newton's third law, the
   classical energy density of homogeneous strains on a periodic block for the Poisson ratios
   of glass and polycarbonate, bonds that break at the critical stretch (counted over the
   lattice here), and a restart file that gives the same forces. */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::format;
using pdtest::run;

namespace {

constexpr double kA = 1.0e-3;

// an n^3 simple cubic block of glass-density nodes, volume a^3
std::string block(int n, const char *boundary)
{
  return format("units si\natom_style peri\natom_modify map array\nlattice sc %g\n", kA) +
         "boundary " + boundary + "\n" +
         format("region box block 0 %g 0 %g 0 %g\ncreate_box 1 box\ncreate_atoms 1 box\n", n, n,
                n) +
         format("set group all density 2440\nset group all volume %g\nneighbor %g bin\n",
                kA * kA * kA, 0.2 * kA);
}

// a smooth displacement field of a few 1e-4 strain
const char *kDisplace = R"(
variable L equal 10*0.001
variable ux atom 2e-6*sin(2*PI*x/v_L)+1e-6*cos(2*PI*(y+z)/v_L)
variable uy atom 2e-6*cos(2*PI*z/v_L)
variable uz atom 1.5e-6*sin(2*PI*(x+y)/v_L)
displace_atoms all move v_ux v_uy v_uz units box
run 0
)";

std::map<long, std::vector<double>> forces_of(const std::string &pair_lines)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, block(10, "s s s") + pair_lines + "run 0\n" + kDisplace);
  auto f = pdtest::forces(lmp);
  pdtest::close_lammps(lmp);
  return f;
}

// classical energy density 1/2 eps:C:eps of an isotropic solid, diagonal strain
double classical(double E, double nu, double ex, double ey, double ez)
{
  const double mu = E / (2.0 * (1.0 + nu)), lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double tr = ex + ey + ez;
  return 0.5 * lambda * tr * tr + mu * (ex * ex + ey * ey + ez * ez);
}

// the speed of a standing wave of wavelength L from the mode velocity the run wrote
// (fix ave/time: step, time, mode velocity): -A w sin(w t), whose first zero after its first
// extremum is T/2; 0 if the run held no half period
double standing_wave_speed(const std::string &file, double L)
{
  std::vector<double> t, v;
  FILE *fp = std::fopen(file.c_str(), "r");
  if (!fp) return 0.0;
  char line[256];
  while (std::fgets(line, sizeof(line), fp)) {
    long step;
    double tt, vv;
    if (line[0] != '#' && std::sscanf(line, "%ld %lf %lf", &step, &tt, &vv) == 3) {
      t.push_back(tt);
      v.push_back(vv);
    }
  }
  std::fclose(fp);
  std::remove(file.c_str());
  double vmax = 0.0;
  for (double x : v) vmax = std::fmax(vmax, std::fabs(x));
  size_t k = 0;
  while (k < v.size() && std::fabs(v[k]) < 0.5 * vmax) k++;
  if (k >= v.size()) return 0.0;
  const double sign = v[k] > 0.0 ? 1.0 : -1.0;
  while (k + 1 < v.size() && v[k + 1] * sign > 0.0) k++;
  if (k + 1 >= v.size()) return 0.0;
  const double crossing = t[k] - v[k] * (t[k + 1] - t[k]) / (v[k + 1] - v[k]);
  return L / (2.0 * crossing);
}

}    // namespace

TEST(PairPDLPS, FreeBlockForcesAreThoseOfPeriLps)
{
  const double K = 14.0e9, G = 11.0e9, delta = 3.0015 * kA;
  const auto mine = forces_of(format("pair_style pd/lps volume pmb\n"
                                     "pair_coeff * * raw %.17g %.17g %.17g 0.5\n",
                                     K, G, delta));
  const auto lammps = forces_of(format("pair_style peri/lps\n"
                                       "pair_coeff * * %.17g %.17g %.17g 0.5 0.0\n",
                                       K, G, delta));
  ASSERT_EQ(mine.size(), 1331u);    // 11^3: a shrink-wrapped box holds both faces
  const double rel = pdtest::max_relative_difference(lammps, mine);
  pdtest::report(
      format("pd/lps against peri/lps, free 11^3 block: max |df| / max |f| = %.3g", rel));
  EXPECT_LT(rel, 1e-10);
  // Newton's third law: the node forces V f sum to zero (equal volumes)
  double sum[3] = {0, 0, 0}, largest = 0.0;
  for (const auto &kv : mine)
    for (int d = 0; d < 3; d++) {
      sum[d] += kv.second[d];
      largest = std::fmax(largest, std::fabs(kv.second[d]));
    }
  for (int d = 0; d < 3; d++) EXPECT_LT(std::fabs(sum[d]), 1e-12 * largest * 1331) << d;
}

TEST(PairPDLPS, HomogeneousStrainsGiveTheClassicalEnergyDensity)
{
  // periodic 10^3 block, delta = 4 dx (HHB partial volumes): every node is a bulk node
  const double E = 72.0e9, delta = 4.0 * kA, eps = 1.0e-4;
  struct Strain {
    const char *name;
    double ex, ey, ez;
  };
  const Strain strains[] = {
      {"uniaxial", eps, 0, 0}, {"volumetric", eps, eps, eps}, {"pure shear", eps, -eps, 0}};
  for (double nu : {0.22, 0.37}) {
    for (const Strain &s : strains) {
      LAMMPS *lmp = pdtest::open_lammps();
      run(lmp, block(10, "p p p") +
                   format("pair_style pd/lps\npair_coeff 1 1 %.17g %.17g 3.8 %.17g\nrun 0\n", E, nu,
                          delta) +
                   format("change_box all x scale %.17g y scale %.17g z scale %.17g remap\nrun 0\n",
                          1.0 + s.ex, 1.0 + s.ey, 1.0 + s.ez));
      const double w = pdtest::evaluate(lmp, "pe") / 1000.0;
      pdtest::close_lammps(lmp);
      // (the engineering strain of the box scale: the classical value of the same stretch)
      const double expected = classical(E, nu, s.ex, s.ey, s.ez);
      pdtest::report(std::string(s.name) + format(" strain, nu %.2f: W / W_classical - 1 = %.3g %%",
                                                  nu, 100.0 * (w / expected - 1.0)));
      EXPECT_NEAR(w / expected, 1.0, 0.01) << s.name << " nu " << nu;
    }
  }
}

TEST(PairPDLPS, BondsPastTheCriticalStretchBreak)
{
  // uniaxial strain eps along x: a bond of direction n stretches by eps n_x^2 (to first
  // order); with s0 = eps / 2 those with n_x^2 > 1/2 break, counted here over the lattice
  const double delta = 3.0015 * kA, eps = 1.0e-4;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp,
      block(10, "p p p") +
          format("pair_style pd/lps volume pmb\npair_coeff * * raw 14e9 11e9 %.17g %.17g\nrun 0\n",
                 delta, 0.5 * eps) +
          format("change_box all x scale %.17g remap\nrun 0\n", 1.0 + eps));
  const double broken = pdtest::evaluate(lmp, "f_PD_FAMILY[2]");
  pdtest::close_lammps(lmp);
  long per_node = 0;
  for (int i = -3; i <= 3; i++)
    for (int j = -3; j <= 3; j++)
      for (int k = -3; k <= 3; k++) {
        const double r2 = i * i + j * j + k * k;
        if (r2 == 0 || std::sqrt(r2) > 3.0015) continue;
        const double r = std::sqrt(r2);
        // the exact stretch of the bond under the box scale
        const double s = std::sqrt((1 + eps) * (1 + eps) * i * i + j * j + k * k) / r - 1.0;
        if (s > 0.5 * eps) per_node++;
      }
  // each bond once
  EXPECT_EQ(broken, 1000.0 * per_node / 2.0);
  EXPECT_GT(per_node, 0);
}

TEST(PairPDLPS, RestartGivesTheSameForces)
{
  const std::string file = "pd_lps.restart";
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, block(10, "s s s") + "pair_style pd/lps\npair_coeff 1 1 72e9 0.22 3.8 0.003\nrun 0\n" +
               kDisplace + "write_restart " + file + "\n");
  const auto before = pdtest::forces(lmp);
  pdtest::close_lammps(lmp);
  lmp = pdtest::open_lammps();
  run(lmp, "read_restart " + file + "\nrun 0\n");
  const auto after = pdtest::forces(lmp);
  pdtest::close_lammps(lmp);
  std::remove(file.c_str());
  ASSERT_EQ(after.size(), before.size());
  // (the rows come back in the file's order: the sums to round-off)
  EXPECT_LT(pdtest::max_relative_difference(before, after), 1e-12);
}

// energy consistent with the forces: a free block with a smooth velocity field (glass's K
// and G, no bond breaks), NVE for the same time at dt and dt/2; the error of kinetic +
// elastic energy falls by about 4 (velocity Verlet is second order)
TEST(PairPDLPS, NveEnergyErrorIsSecondOrderInTheTimeStep)
{
  auto drift = [](double dt_fraction, int steps) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, block(8, "s s s") +
                 "pair_style pd/lps\npair_coeff 1 1 raw 42.86e9 29.5e9 0.003 0.5\n"
                 "fix nve all nve\n"
                 "run 0\n" +
                 format("timestep $(%.17g*f_PD_FAMILY[3])\n", dt_fraction) +
                 "variable vx atom 2.0*sin(PI*y/0.008)\nvariable vy atom 1.5*cos(PI*z/0.008)\n"
                 "variable vz atom 1.0*sin(PI*x/0.008)\nvelocity all set v_vx v_vy v_vz\n"
                 "thermo_style custom step ke pe\nrun 0\n");
    // (atom_style peri: rmass is the density and f a force density, so ke and pe are both
    // sums of energy densities: with equal node volumes their sum is conserved)
    const double e0 = pdtest::evaluate(lmp, "ke") + pdtest::evaluate(lmp, "pe");
    double worst = 0.0;
    for (int k = 0; k < 10; k++) {
      run(lmp, format("run %g\n", steps / 10));
      const double e = pdtest::evaluate(lmp, "ke") + pdtest::evaluate(lmp, "pe");
      worst = std::fmax(worst, std::fabs(e - e0) / e0);
    }
    pdtest::close_lammps(lmp);
    return worst;
  };
  const double coarse = drift(0.4, 200), fine = drift(0.2, 400);
  pdtest::report(format("NVE energy error: %.3g at 0.4 of the stable step, %.3g at 0.2: ratio %.3g",
                        coarse, fine, coarse / fine));
  EXPECT_LT(coarse, 5e-3);
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_LT(coarse / fine, 5.0);
}

// P and S waves: a standing wave of wavelength 60 dx (delta = 3 dx) in a periodic bar,
// its period from the mode's velocity against the classical speeds sqrt((K + 4G/3)/rho)
// and sqrt(G/rho), for glass and for polycarbonate
TEST(PairPDLPS, PAndSWavesTravelAtTheClassicalSpeeds)
{
  struct Material {
    const char *name;
    double E, nu, rho;
  };
  const Material materials[] = {{"glass", 72.0e9, 0.22, 2440.0},
                                {"polycarbonate", 2.4e9, 0.37, 1200.0}};
  const double L = 0.06;
  for (const Material &mat : materials)
    for (const char *mode : {"p", "s"}) {
      const std::string file = std::string("wave_") + mode + ".txt";
      const bool p = mode[0] == 'p';
      const double K = mat.E / (3.0 * (1.0 - 2.0 * mat.nu)), G = mat.E / (2.0 * (1.0 + mat.nu));
      const double classical = std::sqrt((p ? K + 4.0 * G / 3.0 : G) / mat.rho);
      LAMMPS *lmp = pdtest::open_lammps();
      run(lmp,
          format("units si\natom_style peri\natom_modify map array\nboundary p p p\n"
                 "lattice sc 1e-3\nregion box block 0 60 0 8 0 8\ncreate_box 1 box\n"
                 "create_atoms 1 box\nset group all density %.17g\nset group all volume 1e-9\n",
                 mat.rho) +
              format("pair_style pd/lps\npair_coeff 1 1 %.17g %.17g 3.8 0.003\n", mat.E, mat.nu) +
              "neighbor 1e-4 bin\nfix nve all nve\nrun 0\ntimestep $(0.8*f_PD_FAMILY[3])\n" +
              format("variable u atom 1e-7*sin(2*PI*x/%.17g)\n", L) +
              (p ? "displace_atoms all move v_u 0 0 units box\n"
                   "variable s atom sin(2*PI*x/0.06)*vx\n"
                 : "displace_atoms all move 0 v_u 0 units box\n"
                   "variable s atom sin(2*PI*x/0.06)*vy\n") +
              "compute m all reduce sum v_s\nvariable t equal time\n"
              "fix out all ave/time 1 1 1 v_t c_m file " +
              file + "\nrun 600\n");
      pdtest::close_lammps(lmp);
      const double speed = standing_wave_speed(file, L);
      ASSERT_GT(speed, 0.0) << "no half period within the run";
      pdtest::report(std::string(mat.name) + (p ? " P" : " S") +
                     format(" wave: %.1f m/s against %.1f m/s (%+.2f %%)", speed, classical,
                            100.0 * (speed / classical - 1.0)));
      EXPECT_NEAR(speed / classical, 1.0, 0.02) << mat.name << " " << mode;
    }
}

// the 2D models: plane stress and plane strain on a periodic square grid (delta = 4 dx,
// HHB), homogeneous strains against the classical 2D energy densities
TEST(PairPDLPS, PlaneStressAndPlaneStrainGiveTheClassicalEnergyDensity)
{
  const double E = 72.0e9, eps = 1.0e-4;
  struct Case {
    const char *model;
    double nu, ex, ey;
  };
  const Case cases[] = {{"plane/stress", 0.22, eps, 0.0},  {"plane/stress", 0.22, eps, -eps},
                        {"plane/stress", 0.45, eps, eps},  {"plane/strain", 0.22, eps, 0.0},
                        {"plane/strain", 0.37, eps, -eps}, {"plane/strain", 0.37, eps, eps}};
  for (const Case &c : cases) {
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp, format("units si\ndimension 2\natom_style peri\natom_modify map array\n"
                    "boundary p p p\nlattice sq %g\nregion box block 0 20 0 20 -0.5 0.5\n"
                    "create_box 1 box\ncreate_atoms 1 box\nset group all density 2440\n"
                    "set group all volume %g\nneighbor %g bin\n",
                    kA, kA * kA, 0.2 * kA) +
                 "pair_style pd/lps model " + c.model + "\n" +
                 format("pair_coeff 1 1 %.17g %.17g 3.8 %.17g\nrun 0\n", E, c.nu, 4.0 * kA) +
                 format("change_box all x scale %.17g y scale %.17g remap\nrun 0\n", 1.0 + c.ex,
                        1.0 + c.ey));
    const double w = pdtest::evaluate(lmp, "pe") / 400.0;
    pdtest::close_lammps(lmp);
    const bool stress = std::string(c.model) == "plane/stress";
    const double mu = E / (2.0 * (1.0 + c.nu));
    const double expected = stress ? E / (2.0 * (1.0 - c.nu * c.nu)) *
                                         (c.ex * c.ex + c.ey * c.ey + 2.0 * c.nu * c.ex * c.ey)
                                   : 0.5 * E * c.nu / ((1.0 + c.nu) * (1.0 - 2.0 * c.nu)) *
                                             (c.ex + c.ey) * (c.ex + c.ey) +
                                         mu * (c.ex * c.ex + c.ey * c.ey);
    pdtest::report(std::string(c.model) +
                   format(" nu %.2f, strain (%g, %g): W / W_classical - 1 = %.3g %%", c.nu, c.ex,
                          c.ey, 100.0 * (w / expected - 1.0)));
    EXPECT_NEAR(w / expected, 1.0, 0.01) << c.model << " nu " << c.nu;
  }
}

// compute pd/energy/atom with the state-based model: W_i of each node (kappa theta^2 / 2 +
// the deviatoric part), the same as the pair's own per-atom energy of the step, and
// sum_i V_i W_i the ledger's elastic energy
TEST(PairPDLPS, EnergyAtomIsEachNodesEnergyDensity)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, block(10, "s s s") +
               "pair_style pd/lps contact none\npair_coeff 1 1 72e9 0.22 3.8 0.003\n"
               "compute w all pd/energy/atom\ncompute pe all pe/atom\n"
               "compute vf all property/atom vfrac\nvariable vw atom c_w*c_vf\n"
               "compute sumw all reduce sum v_vw\n"
               "compute ledger all pd/energy/ledger\n"
               "thermo_style custom step pe c_sumw c_ledger[2]\nrun 0\n" +
               kDisplace);
  const auto w = pdtest::per_atom_compute(lmp, "w"), pe = pdtest::per_atom_compute(lmp, "pe");
  ASSERT_EQ(w.size(), 1331u);
  double largest = 0.0, diff = 0.0;
  for (const auto &kv : pe) {
    largest = std::fmax(largest, std::fabs(kv.second));
    diff = std::fmax(diff, std::fabs(kv.second - w.at(kv.first)));
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(diff, 1e-10 * largest);
  const double sum = pdtest::evaluate(lmp, "c_sumw"), ledger = pdtest::evaluate(lmp, "c_ledger[2]");
  EXPECT_NEAR(sum, ledger, 1e-12 * std::fabs(ledger));
  pdtest::report(format("pd/energy/atom with pd/lps: against pe/atom %.3g relative; sum V W %.6g "
                        "J, ledger %.6g J",
                        diff / largest, sum, ledger));
  pdtest::close_lammps(lmp);
}

// the bar speed sqrt(E / rho): a standing wave of wavelength 240 dx along a plane-stress
// strip 60 dx wide with free edges (1D stress; delta = 3 dx), glass and polycarbonate. The
// nodes within delta of a free edge are stiffer (the strip's speed is +6.0 % at 10 dx wide,
// +3.5 % at 20, +2.0 % at 40 for glass); at 80 dx the strip is no longer slender (+2.7 %)
TEST(PairPDLPS, BarWavesTravelAtTheBarSpeed)
{
  struct Material {
    const char *name;
    double E, nu, rho;
  };
  const Material materials[] = {{"glass", 72.0e9, 0.22, 2440.0},
                                {"polycarbonate", 2.4e9, 0.37, 1200.0}};
  const double L = 0.24;
  for (const Material &mat : materials) {
    const std::string file = "wave_bar.txt";
    const double classical = std::sqrt(mat.E / mat.rho);
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp,
        format("units si\ndimension 2\natom_style peri\natom_modify map array\n"
               "boundary p s p\nlattice sq 1e-3 origin 0 0.5 0\n"
               "region box block 0 240 0 60 -0.5 0.5\ncreate_box 1 box\n"
               "create_atoms 1 box\nset group all density %.17g\nset group all volume 1e-6\n",
               mat.rho) +
            format("pair_style pd/lps model plane/stress\npair_coeff 1 1 %.17g %.17g 3.8 0.003\n",
                   mat.E, mat.nu) +
            "neighbor 1e-4 bin\nfix nve all nve\nrun 0\ntimestep $(0.8*f_PD_FAMILY[3])\n" +
            format("variable u atom 1e-7*sin(2*PI*x/%.17g)\n", L) +
            "displace_atoms all move v_u 0 0 units box\n" +
            format("variable s atom sin(2*PI*x/%.17g)*vx\n", L) +
            "compute m all reduce sum v_s\nvariable t equal time\n"
            "fix out all ave/time 1 1 1 v_t c_m file " +
            file + "\nrun 1500\n");
    pdtest::close_lammps(lmp);
    const double speed = standing_wave_speed(file, L);
    ASSERT_GT(speed, 0.0) << "no half period within the run";
    pdtest::report(std::string(mat.name) +
                   format(" bar wave: %.1f m/s against sqrt(E/rho) = %.1f m/s (%+.2f %%)", speed,
                          classical, 100.0 * (speed / classical - 1.0)));
    EXPECT_NEAR(speed / classical, 1.0, 0.02) << mat.name;
  }
}

// isotropy cubic at m = 3: the same strains on a periodic 9^3 block with delta = 3 dx
// (HHB), for the Poisson ratios of the validation list; without the weight the lattice's
// anisotropy leaves about 1 % (the largest, pure shear)
TEST(PairPDLPS, IsotropyCubicGivesTheClassicalEnergyDensityAtMThree)
{
  const double E = 72.0e9, delta = 3.0 * kA, eps = 1.0e-4;
  struct Strain {
    const char *name;
    double ex, ey, ez;
  };
  const Strain strains[] = {{"uniaxial", eps, 0, 0}, {"pure shear", eps, -eps, 0}};
  double worst_plain = 0.0, worst_cubic = 0.0;
  for (double nu : {0.15, 0.22, 0.3, 0.37, 0.45})
    for (const Strain &s : strains)
      for (const char *iso : {"none", "cubic"}) {
        LAMMPS *lmp = pdtest::open_lammps();
        run(lmp,
            block(9, "p p p") + "pair_style pd/lps isotropy " + iso + "\n" +
                // (a G0 whose critical stretch no bond reaches at nu = 0.45)
                format("pair_coeff 1 1 %.17g %.17g 1.0e6 %.17g\nrun 0\n", E, nu, delta) +
                format("change_box all x scale %.17g y scale %.17g z scale %.17g remap\nrun 0\n",
                       1.0 + s.ex, 1.0 + s.ey, 1.0 + s.ez));
        EXPECT_EQ(pdtest::evaluate(lmp, "f_PD_FAMILY[2]"), 0.0) << "no bond may break";
        const double w = pdtest::evaluate(lmp, "pe") / 729.0;
        pdtest::close_lammps(lmp);
        const double err = std::fabs(w / classical(E, nu, s.ex, s.ey, s.ez) - 1.0);
        double &worst = std::string(iso) == "cubic" ? worst_cubic : worst_plain;
        worst = std::fmax(worst, err);
        if (std::string(iso) == "cubic") EXPECT_LT(err, 0.01) << s.name << " nu " << nu;
      }
  pdtest::report(format("m = 3 (delta = 3 dx, HHB), nu 0.15-0.45: largest |W / W_classical - 1| "
                        "%.3g %% without the isotropy weight, %.3g %% with it",
                        100.0 * worst_plain, 100.0 * worst_cubic));
  EXPECT_LT(worst_cubic, worst_plain);
}

// the same in 2D: plane stress and plane strain on a periodic 12 x 12 square grid, delta =
// 3 dx (HHB); without the weight pure shear is off by 3.7 %
TEST(PairPDLPS, IsotropyCubicGivesTheClassical2DEnergyDensityAtMThree)
{
  const double E = 72.0e9, eps = 1.0e-4;
  double worst_plain = 0.0, worst_cubic = 0.0;
  for (const char *model : {"plane/stress", "plane/strain"})
    for (double nu : {0.22, 0.45})
      for (double ey : {0.0, -eps})
        for (const char *iso : {"none", "cubic"}) {
          LAMMPS *lmp = pdtest::open_lammps();
          run(lmp, std::string("units si\ndimension 2\natom_style peri\natom_modify map array\n"
                               "boundary p p p\nlattice sq 1e-3\n"
                               "region box block 0 12 0 12 -0.5 0.5\ncreate_box 1 box\n"
                               "create_atoms 1 box\nset group all density 2440\n"
                               "set group all volume 1e-6\nneighbor 2e-4 bin\n") +
                       "pair_style pd/lps model " + model + " isotropy " + iso + "\n" +
                       format("pair_coeff 1 1 %.17g %.17g 1.0e6 0.003\nrun 0\n", E, nu) +
                       format("change_box all x scale %.17g y scale %.17g remap\nrun 0\n",
                              1.0 + eps, 1.0 + ey));
          const double w = pdtest::evaluate(lmp, "pe") / 144.0;
          pdtest::close_lammps(lmp);
          const bool stress = std::string(model) == "plane/stress";
          const double mu = E / (2.0 * (1.0 + nu));
          const double lambda =
              stress ? E * nu / (1.0 - nu * nu) : E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
          const double tr = eps + ey;
          const double expected = 0.5 * lambda * tr * tr + mu * (eps * eps + ey * ey);
          const double err = std::fabs(w / expected - 1.0);
          double &worst = std::string(iso) == "cubic" ? worst_cubic : worst_plain;
          worst = std::fmax(worst, err);
          if (std::string(iso) == "cubic") EXPECT_LT(err, 0.01) << model << " nu " << nu;
        }
  pdtest::report(format("2D, m = 3 (HHB), nu 0.22 and 0.45: largest |W / W_classical - 1| "
                        "%.3g %% without the isotropy weight, %.3g %% with it",
                        100.0 * worst_plain, 100.0 * worst_cubic));
  EXPECT_LT(worst_cubic, 0.1 * worst_plain);
}
