/* pair_style pd/bond between runs: the stable time step follows a change of the pair
   coefficients, densities or volumes (the bound of the families as built was kept before,
   so a stiffer or lighter material ran at a time step 10x its bound without a word), and
   it includes the unit style's force-to-acceleration factor. */

#include "lmp_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

using LAMMPS_NS::LAMMPS;

namespace {

// a 2D glass plate of 20 x 10 nodes, 1 mm apart, m = 3, in SI or in metal units (every
// input converted by the exact SI factors)
std::string plate(bool metal)
{
  const double NA = 6.02214076e23, eV = 1.602176634e-19;
  const double L = metal ? 1e-10 : 1.0, M = metal ? 1e-3 / NA : 1.0;
  const double P = metal ? 1e5 : 1.0, Eg = metal ? eV : 1.0;
  const double dx = 1e-3 / L;
  std::ostringstream s;
  s.precision(17);
  s << "units " << (metal ? "metal" : "si") << "\n"
    << "dimension 2\nboundary s s p\natom_style peri\natom_modify map array\n"
    << "lattice sq " << dx << "\nregion plate block 0 20 0 10 -0.5 0.5\n"
    << "create_box 1 plate\ncreate_atoms 1 region plate\n"
    << "set group all density " << 2440.0 * L * L * L / M << "\n"
    << "set group all volume " << dx * dx << "\n"
    << "pair_style pd/bond\n"
    << "pair_coeff 1 1 " << 72e9 / P << " " << 3.8 * L * L / Eg << " " << 3e-3 / L << "\n"
    << "neighbor " << 5e-4 / L << " bin\n"
    << "fix 1 all nve\ncompute bonds all pd/bonds\nthermo_style custom step c_bonds[4]\n";
  return s.str();
}

std::string read_file(const std::string &name)
{
  std::ifstream in(name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}    // namespace

// the bound after a 100x stiffer pair_coeff or a 100x lower density is 1/10 of the first
// one, in fix PD_FAMILY's vector and in the log, and the time step set from the first one
// gets the warning
TEST(StableBound, FollowsCoefficientAndDensityChangesBetweenRuns)
{
  const std::string log = "pair_guards_bound.log";
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  pdtest::run(lmp, plate(false) + "run 0\ntimestep $(0.8*f_PD_FAMILY[3])\nrun 10");
  const double bound0 = pdtest::evaluate(lmp, "f_PD_FAMILY[3]");
  pdtest::run(lmp, "pair_coeff 1 1 72e11 3.8 3e-3\nrun 1");
  const double stiff = pdtest::evaluate(lmp, "f_PD_FAMILY[3]");
  const double stiff_intact = pdtest::compute_vector(lmp, "bonds", 4);
  pdtest::run(lmp, "pair_coeff 1 1 72e9 3.8 3e-3\nset group all density 24.4\nrun 0");
  const double light = pdtest::evaluate(lmp, "f_PD_FAMILY[3]");
  pdtest::close_lammps(lmp);
  pdtest::report(pdtest::format("bound %.6g s, 100x E %.6g s, density / 100 %.6g s", bound0,
                                stiff, light));
  EXPECT_NEAR(stiff / bound0, 0.1, 1e-12);
  EXPECT_NEAR(light / bound0, 0.1, 1e-12);
  EXPECT_NEAR(stiff / stiff_intact, 1.0, 1e-12);
  const std::string text = read_file(log);
  EXPECT_NE(text.find("exceeds the stable bound"), std::string::npos);
  EXPECT_NE(text.find("computed again from the intact bonds"), std::string::npos);
  std::remove(log.c_str());
}

// metal units: the bound in ps is the SI bound in s times 1e12 (to the precision of
// LAMMPS's conversion constants); without force->ftm2v it was about 98x too large
TEST(StableBound, IsTheSameTimeInMetalUnits)
{
  LAMMPS *si = pdtest::open_lammps();
  pdtest::run(si, plate(false) + "run 0");
  const double bound_si = pdtest::evaluate(si, "f_PD_FAMILY[3]");
  pdtest::close_lammps(si);
  LAMMPS *metal = pdtest::open_lammps();
  pdtest::run(metal, plate(true) + "run 0");
  const double bound_metal = pdtest::evaluate(metal, "f_PD_FAMILY[3]") * 1e-12;
  pdtest::close_lammps(metal);
  pdtest::report(pdtest::format("bound si %.10g s, metal %.10g s", bound_si, bound_metal));
  EXPECT_NEAR(bound_metal / bound_si, 1.0, 1e-6);
}
