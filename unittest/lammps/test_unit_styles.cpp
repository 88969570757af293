/* Every unit style gives the same physics: one pre-cracked glass plate pulled apart by an
   initial velocity field, run in units si, metal, real and cgs with every input converted by
   the exact SI values of the units, and in lj with the inputs reduced by the node spacing,
   the node mass rho dx^3 and the energy E dx^3. Positions, broken bonds, pe and ke, the
   stable time step, compute pd/jintegral's J and compute pd/damage/atom, converted back to
   SI, must agree with the si run to the precision of LAMMPS's conversion constants
   (force->nktv2p, ftm2v, mvv2e have 8 to 10 digits in metal and real). */

#include "lmp_fixture.h"

#include "exceptions.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {

constexpr double kAvogadro = 6.02214076e23;
constexpr double kElectronVolt = 1.602176634e-19;    // J
constexpr double kKcalPerMol = 4184.0 / kAvogadro;   // J
constexpr double kGramPerMol = 1.0e-3 / kAvogadro;   // kg

// the scene in SI
constexpr double kDx = 1.0e-3;           // node spacing, m
constexpr int kNx = 30, kNy = 16;        // nodes
constexpr double kThickness = 1.0e-3;    // m
constexpr double kE = 72.0e9;            // Pa
constexpr double kG0 = 3.8;              // J/m^2
constexpr double kRho = 2440.0;          // kg/m^3
constexpr double kDelta = 3.0e-3;        // m
constexpr double kV0 = 1.0;              // m/s, the speed of the top and bottom edges
constexpr double kDt = 1.0e-7;           // s, about 0.48 of the stable bound
constexpr int kSteps = 100;

// a unit style: the SI values of its units
struct Units {
  const char *style;
  double length, time, mass, energy, pressure;
  double velocity() const { return length / time; }
  double density() const { return mass / (length * length * length); }
  double energy_density() const { return energy / (length * length * length); }
  double energy_per_area() const { return energy / (length * length); }
};

const Units kSI = {"si", 1.0, 1.0, 1.0, 1.0, 1.0};
const Units kMetal = {"metal", 1.0e-10, 1.0e-12, kGramPerMol, kElectronVolt, 1.0e5};
const Units kReal = {"real", 1.0e-10, 1.0e-15, kGramPerMol, kKcalPerMol, 101325.0};
const Units kCgs = {"cgs", 1.0e-2, 1.0, 1.0e-3, 1.0e-7, 0.1};
// lj: length dx, mass rho dx^3, energy E dx^3; then time dx sqrt(rho/E), pressure E, and
// LAMMPS's conversion factors are all 1
const Units kLJ = {"lj",
                   kDx,
                   kDx * std::sqrt(kRho / kE),
                   kRho * kDx * kDx * kDx,
                   kE * kDx * kDx * kDx,
                   kE};

std::string num(double v)
{
  return pdtest::format("%.17g", v);
}

// what the run gives, in SI
struct Result {
  std::string error;    // a LAMMPS ERROR, or ""
  std::map<long, std::vector<double>> x, u;
  double bonds = 0, broken_at_start = 0, broken = 0;
  double pe = 0, ke = 0, dt_family = 0, dt_intact = 0, dt_sharp = 0;
  double j[3] = {0, 0, 0};
  double tips[10] = {0};    // compute pd/cracktip's vector
  std::map<long, double> damage;
};

std::string scene(const Units &u)
{
  const double L = u.length;
  // lj's lattice argument is a reduced density: (1/spacing)^2 in 2D
  const double lattice = std::string(u.style) == "lj" ? std::pow(L / kDx, 2) : kDx / L;
  const double yc = 0.5 * kNy * kDx;
  std::string s;
  s += std::string("units ") + u.style + "\n";
  s += "dimension 2\nboundary s s p\natom_style peri\natom_modify map array\n";
  s += "lattice sq " + num(lattice) + " origin 0.5 0.5 0.0\n";
  s += pdtest::format("region plate block 0 %g 0 %g -0.5 0.5\n", kNx, kNy);
  s += "create_box 1 plate\ncreate_atoms 1 box\n";
  s += "set group all volume " + num(kDx * kDx * kThickness / (L * L * L)) + "\n";
  s += "set group all density " + num(kRho / u.density()) + "\n";
  // the same skin in every style (the defaults differ)
  s += "neighbor " + num(kDx / L) + " bin\n";
  s += "pair_style pd/bond thickness " + num(kThickness / L) + "\n";
  s += "pair_coeff 1 1 " + num(kE / u.pressure) + " " + num(kG0 / u.energy_per_area()) + " " +
       num(kDelta / L) + "\n";
  // from outside the left edge to x = 15.2 dx, between node rows: no bond passes through an
  // end of it or along it, so round-off decides no crossing
  s += "fix crack all pd/precrack segment " + num(-kDx / L) + " " + num(yc / L) + " " +
       num(15.2 * kDx / L) + " " + num(yc / L) + "\n";
  s += "fix nve all nve\n";
  s += "compute dmg all pd/damage/atom\ncompute bonds all pd/bonds\n";
  // around the pre-crack's tip, 4 mm (more than delta) from the edges
  s += "compute J all pd/jintegral contour " + num(10 * kDx / L) + " " + num(20 * kDx / L) + " " +
       num(4 * kDx / L) + " " + num(12 * kDx / L) + "\n";
  // the tips from the pre-crack's tip, invoked every 10 steps by thermo for the speeds; the
  // window is no multiple of that, so that no comparison of times is a tie
  s += "compute tips all pd/cracktip seed " + num(15.2 * kDx / L) + " " + num(yc / L) +
       " window " + num(2.5e-6 / u.time) + "\n";
  s += "thermo 10\nthermo_style custom step pe ke c_tips[1] c_tips[5]\nthermo_modify norm no\n";
  // v_y from -v0 at the bottom edge to +v0 at the top: opens the crack
  s += "variable vy atom " + num(kV0 / u.velocity()) + "*(y-" + num(yc / L) + ")/" +
       num(yc / L) + "\n";
  s += "velocity all set 0.0 v_vy 0.0 units box\n";
  s += "timestep " + num(kDt / u.time) + "\n";
  return s;
}

Result run_scene(const Units &u)
{
  Result r;
  LAMMPS *lmp = pdtest::open_lammps();
  try {
    pdtest::run(lmp, scene(u) + "run 0");
    r.broken_at_start = pdtest::evaluate(lmp, "f_PD_FAMILY[2]");
    pdtest::run(lmp, "run " + std::to_string(kSteps));
    const double L = u.length;
    const auto x = pdtest::positions(lmp);
    const auto x0 = pdtest::reference_positions(lmp);
    for (const auto &kv : x) {
      std::vector<double> xs(3), us(3);
      for (int d = 0; d < 3; d++) {
        xs[d] = kv.second[d] * L;
        us[d] = (kv.second[d] - x0.at(kv.first)[d]) * L;
      }
      r.x[kv.first] = xs;
      r.u[kv.first] = us;
    }
    r.bonds = pdtest::evaluate(lmp, "f_PD_FAMILY[1]");
    r.broken = pdtest::evaluate(lmp, "f_PD_FAMILY[2]");
    // thermo pe and ke of atom_style peri: sums of energy densities over the nodes
    r.pe = pdtest::evaluate(lmp, "pe") * u.energy_density();
    r.ke = pdtest::evaluate(lmp, "ke") * u.energy_density();
    r.dt_family = pdtest::evaluate(lmp, "f_PD_FAMILY[3]") * u.time;
    r.dt_intact = pdtest::compute_vector(lmp, "bonds", 4) * u.time;
    r.dt_sharp = pdtest::evaluate(lmp, "f_PD_FAMILY[4]") * u.time;
    for (int k = 0; k < 3; k++)
      r.j[k] = pdtest::compute_vector(lmp, "J", k + 1) * u.energy_per_area();
    r.damage = pdtest::per_atom_compute(lmp, "dmg");
    // tips, length, tip x y, speed, largest speed, branching time, point x y, angle
    const double scale[10] = {1.0, L, L, L, u.velocity(), u.velocity(), u.time, L, L, 1.0};
    for (int k = 0; k < 10; k++) r.tips[k] = pdtest::compute_vector(lmp, "tips", k + 1) * scale[k];
  } catch (LAMMPS_NS::LAMMPSException &e) {
    r.error = e.what();
  }
  pdtest::close_lammps(lmp);
  return r;
}

const Result &si()
{
  static const Result r = run_scene(kSI);
  return r;
}

double rel(double a, double b)
{
  return std::fabs(a - b) / std::max(std::fabs(b), 1e-300);
}

// largest |a - b| over the nodes and components, over the scale
double max_diff(const std::map<long, std::vector<double>> &a,
                const std::map<long, std::vector<double>> &b, double scale)
{
  if (a.size() != b.size()) return INFINITY;
  return pdtest::max_difference(a, b) / scale;
}

double max_abs_component(const std::map<long, std::vector<double>> &a)
{
  double m = 0.0;
  for (const auto &kv : a)
    for (double v : kv.second) m = std::max(m, std::fabs(v));
  return m;
}

// measured agreement with si and the bounds they must stay below; the bounds are set just
// above what the build measured (see the report lines), per style, as the error comes from
// the digits of that style's constants
struct Bounds {
  double position, displacement, energy, timestep, j, damage, tip;
};

void compare_with_si(const Units &u, const Bounds &b)
{
  const Result &ref = si();
  ASSERT_EQ(ref.error, "") << "si: " << ref.error;
  const Result r = run_scene(u);
  ASSERT_EQ(r.error, "") << u.style << ": " << r.error;
  const std::string tag = std::string(u.style) + " vs si: ";

  EXPECT_EQ(r.bonds, ref.bonds) << tag << "bonds";
  EXPECT_EQ(r.broken_at_start, ref.broken_at_start) << tag << "bonds cut by the pre-crack";
  EXPECT_EQ(r.broken, ref.broken) << tag << "broken bonds";
  pdtest::report(tag + pdtest::format("broken bonds %.0f (%.0f by the pre-crack, %.0f in the run) "
                                      "against %.0f",
                                      r.broken, r.broken_at_start, r.broken - r.broken_at_start,
                                      ref.broken));

  const double plate = kNx * kDx;
  const double dpos = max_diff(r.x, ref.x, plate);
  const double ddisp = max_diff(r.u, ref.u, max_abs_component(ref.u));
  pdtest::report(tag + pdtest::format("positions %.3g of the plate size, displacements %.3g of "
                                      "the largest (%.3g m)",
                                      dpos, ddisp, max_abs_component(ref.u)));
  EXPECT_LT(dpos, b.position) << tag << "positions";
  EXPECT_LT(ddisp, b.displacement) << tag << "displacements";

  const double dpe = rel(r.pe, ref.pe), dke = rel(r.ke, ref.ke);
  pdtest::report(tag + pdtest::format("pe %.10g J/m^3 (rel. diff %.3g), ke %.10g J/m^3 (%.3g)",
                                      r.pe, dpe, r.ke, dke));
  EXPECT_LT(dpe, b.energy) << tag << "pe " << r.pe << " against " << ref.pe;
  EXPECT_LT(dke, b.energy) << tag << "ke " << r.ke << " against " << ref.ke;

  const double ddt = rel(r.dt_family, ref.dt_family), ddti = rel(r.dt_intact, ref.dt_intact);
  pdtest::report(tag + pdtest::format("stable time step %.10g s (rel. diff %.3g), of the intact "
                                      "bonds %.10g s (%.3g)",
                                      r.dt_family, ddt, r.dt_intact, ddti));
  EXPECT_LT(ddt, b.timestep) << tag << "f_PD_FAMILY[3] " << r.dt_family << " against "
                             << ref.dt_family;
  EXPECT_LT(ddti, b.timestep) << tag << "compute pd/bonds [4] " << r.dt_intact << " against "
                              << ref.dt_intact;
  // the sharp bound: Lanczos iterations on the converted inputs (round-off of its own)
  const double dds = rel(r.dt_sharp, ref.dt_sharp);
  pdtest::report(tag + pdtest::format("sharp stable time step %.10g s (rel. diff %.3g)",
                                      r.dt_sharp, dds));
  EXPECT_LT(dds, std::max(b.timestep, 1.0e-10))
      << tag << "f_PD_FAMILY[4] " << r.dt_sharp << " against " << ref.dt_sharp;

  const double jscale = std::max({std::fabs(ref.j[0]), std::fabs(ref.j[1]), std::fabs(ref.j[2])});
  double dj = 0.0;
  for (int k = 0; k < 3; k++) dj = std::max(dj, std::fabs(r.j[k] - ref.j[k]) / jscale);
  pdtest::report(tag + pdtest::format("J %.10g J/m^2 (contour %.6g, domain %.6g), diff %.3g of J",
                                      r.j[0], r.j[1], r.j[2], dj));
  EXPECT_LT(dj, b.j) << tag << "J " << r.j[0] << " against " << ref.j[0];

  // lengths against the plate, speeds against the edge speed, the time against the run's
  double dtip = 0.0;
  const double tip_scale[10] = {1.0, plate, plate, plate, kV0, kV0, kSteps * kDt, plate, plate,
                                1.0};
  for (int k = 0; k < 10; k++)
    dtip = std::max(dtip, std::fabs(r.tips[k] - ref.tips[k]) / tip_scale[k]);
  pdtest::report(tag + pdtest::format("crack tips %g, length %.6g m, tip speed %.6g m/s (largest "
                                      "%.6g); largest difference %.3g",
                                      r.tips[0], r.tips[1], r.tips[4], r.tips[5], dtip));
  EXPECT_EQ(r.tips[0], ref.tips[0]) << tag << "number of crack tips";
  EXPECT_LT(dtip, b.tip) << tag << "compute pd/cracktip";

  double dd = r.damage.size() == ref.damage.size() ? 0.0 : INFINITY;
  for (const auto &kv : ref.damage)
    if (r.damage.count(kv.first)) dd = std::max(dd, std::fabs(r.damage.at(kv.first) - kv.second));
  pdtest::report(tag + pdtest::format("damage: largest difference %.3g", dd));
  EXPECT_LT(dd, b.damage) << tag << "damage";
}

}    // namespace

// the scene is what the comparison needs: bonds break in the run, around the pre-crack
TEST(UnitStyles, SceneBreaksBondsInSI)
{
  const Result &r = si();
  ASSERT_EQ(r.error, "") << r.error;
  pdtest::report(pdtest::format("si: %.0f bonds, %.0f cut by the pre-crack, %.0f broken in %g "
                                "steps; stable time step %.6g s, dt %.3g s",
                                r.bonds, r.broken_at_start, r.broken - r.broken_at_start, kSteps,
                                r.dt_family, kDt));
  EXPECT_GT(r.broken - r.broken_at_start, 20.0);
  EXPECT_LT(r.broken - r.broken_at_start, 1000.0);
  EXPECT_LT(kDt, 0.8 * r.dt_family);
  EXPECT_GT(r.j[0], 0.0);
}

// measured with LAMMPS 4 Jul 2026 (Release build, x86-64): positions 1.3e-11 of the plate,
// displacements 5.6e-8 of the largest, pe 4.0e-7, ke 1.5e-7, stable step 7.4e-8, J 1.1e-6,
// damage 4.4e-16, tip speed 1.1e-7 of the edge speed (metal's nktv2p = 1.6021765e6 is 8.4e-8 above 1 eV/A^3 in bar, its mvv2e 6.3e-8 below the
// exact value; the energies move by about twice the relative change of E)
TEST(UnitStyles, MetalMatchesSI)
{
  compare_with_si(kMetal, {3e-11, 1.2e-7, 8e-7, 1.5e-7, 2.5e-6, 1e-14, 2.5e-7});
}

// measured: positions 1.0e-11, displacements 4.4e-8, pe 2.6e-7, ke 1.7e-7, stable step 5.8e-8,
// J 8.5e-7, damage 4.4e-16, tip speed 8.5e-8
TEST(UnitStyles, RealMatchesSI)
{
  compare_with_si(kReal, {3e-11, 1e-7, 6e-7, 1.2e-7, 2e-6, 1e-14, 2e-7});
}

// cgs is consistent (its conversion factors are 1): round-off only; measured positions
// 1.0e-15, displacements 4.6e-12, pe 3.3e-12, ke 8.8e-13, stable step 0, J 1.9e-12, damage
// 8.9e-16, tip speed 3.7e-12
TEST(UnitStyles, CgsMatchesSI)
{
  compare_with_si(kCgs, {1e-14, 5e-11, 5e-11, 1e-14, 2e-10, 1e-14, 5e-11});
}

// the same scene reduced by dx, rho dx^3 and E dx^3 gives the same nondimensional trajectory;
// measured positions 8.1e-16, displacements 3.7e-12, pe 2.6e-12, ke 7.7e-13, stable step
// 6.4e-16, J 1.7e-11, damage 5.6e-16, tip speed 1.0e-12
TEST(UnitStyles, LJReducedMatchesSI)
{
  compare_with_si(kLJ, {1e-14, 5e-11, 5e-11, 1e-14, 2e-10, 1e-14, 5e-11});
}
