/* fix pd/projectile in every unit style: the same impact (a steel sphere through a small 3D
   glass plate of 10 x 10 x 3 nodes, 60 steps, two contact sub-steps a step, bonds breaking)
   in units si, metal and cgs, every input converted with exact SI factors, gives the same
   trajectory, residual speed, perforation time and energies in SI to 1e-6 (LAMMPS's metal
   constants have about 8 digits), with the projection and with the penalty shell, with
   pd/bond's raw form (c in force/volume^2) and its engineering form (E in pressure units,
   G0 in energy/area). */

#include "lmp_fixture.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::format;

namespace {

// one unit of length, mass, time, energy and pressure of the style, in SI
struct Units {
  const char *style;
  double L, M, T, E, P;
  double F() const { return E / L; }
};
const double kAvogadro = 6.02214076e23, kElectronVolt = 1.602176634e-19;
const Units kSI{"si", 1.0, 1.0, 1.0, 1.0, 1.0};
const Units kMetal{"metal", 1.0e-10, 1.0e-3 / kAvogadro, 1.0e-12, kElectronVolt, 1.0e5};
const Units kCGS{"cgs", 1.0e-2, 1.0e-3, 1.0, 1.0e-7, 0.1};

// the impact in SI
constexpr double kDx = 1.0e-3, kRho = 2440.0, kC = 3.4e21, kDelta = 3.0e-3, kS0 = 2.0e-3;
constexpr double kR = 2.5e-3, kRhoSteel = 7850.0, kVx = 300.0, kVz = -3000.0, kDt = 5.0e-8;
constexpr double kZ0 = 3.0e-3 - 0.5e-3 + kR + 1.0e-4, kOffset = 1.0e-4;
constexpr double kPenaltyK = 1.0e10, kPenaltyH = 5.0e-5;
constexpr double kE = 72.0e9, kG0 = 3.8;    // engineering form: Pa, J/m^2
constexpr int kSteps = 60;

// per step, in SI: centre (3), velocity (3), kinetic energy, perforated, residual speed,
// perforation time, energy given by the projection, target kinetic + elastic energy
using Row = std::vector<double>;

std::vector<Row> impact(const Units &u, bool penalty, bool engineering)
{
  const double L = u.L, M = u.M, T = u.T, E = u.E, F = u.F();
  const double V = L * L * L;
  std::string deck =
      std::string("units ") + u.style +
      format(R"(
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc %.17g origin 0.5 0.5 0.5
region plate block -5 5 -5 5 0 3
create_box 1 plate
create_atoms 1 region plate
)",
             kDx / L) +
      format("set group all density %.17g\nset group all volume %.17g\n", kRho / (M / V),
             kDx * kDx * kDx / V) +
      (engineering ? format("pair_style pd/bond\npair_coeff * * %.17g %.17g %.17g\n", kE / u.P,
                            kG0 / (E / (L * L)), kDelta / L)
                   : format("pair_style pd/bond\npair_coeff * * raw %.17g %.17g %.17g\n",
                            kC / (F / (V * V)), kDelta / L, kS0)) +
      format("neighbor %.17g bin\nneigh_modify every 1 delay 0 check yes\nfix nve all nve\n",
             kDx / L) +
      format("fix p all pd/projectile %.17g 0 0 %.17g %.17g 0 %.17g density %.17g ", kR / L,
             kZ0 / L, kVx / (L / T), kVz / (L / T), kRhoSteel / (M / V)) +
      format("perforation %.17g", kOffset / L) +
      (penalty ? format(" contact penalty %.17g %.17g", kPenaltyK / (F / (L * L)), kPenaltyH / L)
               : std::string()) +
      format("\ntimestep %.17g\n", kDt / T) +
      // target kinetic + elastic energy: the energy densities times the node volume
      format("compute ke all ke\ncompute pe all pe\nvariable et equal %.17g*(c_ke+c_pe)\n",
             kDx * kDx * kDx / V);
  const std::string file = std::string("pdfrac_test_projectile_units_") + u.style + ".txt";
  deck += "fix rec all ave/time 1 1 1 f_p[1] f_p[2] f_p[3] f_p[4] f_p[5] f_p[6] f_p[12] f_p[13] "
          "f_p[14] f_p[15] f_p[17] v_et format \" %.17g\" file " +
          file + "\nrun " + std::to_string(kSteps) + "\n";
  LAMMPS *lmp = pdtest::open_lammps();
  pdtest::run(lmp, deck);
  pdtest::close_lammps(lmp);
  std::vector<Row> rows;
  std::ifstream in(file);
  std::string line;
  // to SI: lengths, velocities, energy, flag, speed, time, energies
  const double scale[12] = {L, L, L, L / T, L / T, L / T, E, 1.0, L / T, T, E, E};
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double step, value;
    ss >> step;
    Row row;
    while (ss >> value) row.push_back(value * scale[row.size()]);
    if (row.size() == 12) rows.push_back(row);
  }
  std::remove(file.c_str());
  return rows;
}

}    // namespace

TEST(ProjectileUnits, SameImpactInSiMetalAndCgs)
{
  const double v0 = std::sqrt(kVx * kVx + kVz * kVz);
  const double e0 = 0.5 * kRhoSteel * 4.0 / 3.0 * pdtest::kPi * kR * kR * kR * v0 * v0;
  // what each column is compared against
  const double ref[12] = {kR, kR, kR, v0, v0, v0, e0, 1.0, v0, kDt, e0, e0};
  struct Variant {
    bool penalty, engineering;
    const char *name;
  };
  for (const Variant &var :
       {Variant{false, false, "projection, raw c"}, Variant{true, false, "penalty shell, raw c"},
        Variant{false, true, "projection, E and G0"}}) {
    const auto si = impact(kSI, var.penalty, var.engineering);
    ASSERT_EQ(si.size(), static_cast<size_t>(kSteps + 1));
    EXPECT_EQ(si.back()[7], 1.0) << "the sphere must perforate the plate";
    EXPECT_LT(si.back()[8], 0.99 * v0) << "the plate must slow the sphere down";
    EXPECT_GT(si.back()[10], 1.0e-3 * e0) << "the projection must give the plate energy";
    for (const Units &u : {kMetal, kCGS}) {
      const auto other = impact(u, var.penalty, var.engineering);
      ASSERT_EQ(other.size(), si.size()) << u.style;
      double worst = 0.0;
      int worst_col = 0;
      for (size_t s = 0; s < si.size(); s++)
        for (int k = 0; k < 12; k++) {
          const double d = std::fabs(other[s][k] - si[s][k]) / ref[k];
          if (d > worst) {
            worst = d;
            worst_col = k;
          }
        }
      pdtest::report(std::string("units ") + u.style + " vs si, " + var.name + ": " +
                     format("largest difference %.3g (relative, column %.0f); residual speed "
                            "%.10g vs %.10g m/s, perforation at %.8g vs %.8g us",
                            worst, worst_col, other.back()[8], si.back()[8], other.back()[9] * 1e6,
                            si.back()[9] * 1e6));
      EXPECT_LT(worst, 1.0e-6) << u.style;
      EXPECT_NEAR(other.back()[8], si.back()[8], 1.0e-6 * v0) << u.style;
    }
  }
}
