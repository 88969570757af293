/* bond constants c0 and s0 from E, G0, delta: the closed forms of the reference table
   (pd-reference.md section 1), the glass example, the inverse fracture_energy(), the
   forced Poisson ratios, and both matchings redone from their definitions by quadrature */

#include "core/kernel.h"
#include "core/material.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using pdfrac::BondConstants;
using pdfrac::Kernel;
using pdfrac::Model;

namespace {

constexpr double kPi = 3.14159265358979323846;

// soda-lime glass, the reference's example
constexpr double kGlassE = 72.0e9;
constexpr double kGlassG0 = 3.8;
constexpr double kGlassDelta = 1.0e-3;

const Kernel &kernel(const char *name)
{
  const Kernel *k = pdfrac::find_kernel(name);
  if (!k) ADD_FAILURE() << "kernel " << name << " not registered";
  static const Kernel none{"none", nullptr};
  return k ? *k : none;
}

double relative_error(double value, double exact)
{
  return std::fabs(value - exact) / std::fabs(exact);
}

// one row of the table, half of it (one kernel), written as in the table with M = E in 2D
// and M = k (bulk modulus) in 3D:
//   c0 = c_factor M / (pi h delta^3) in 2D, c_factor k / (pi delta^4) in 3D
//   s0 = sqrt(s_factor G0 / (M delta))
struct TableRow {
  Model model;
  const char *kernel;
  double c_factor, s_factor;
};

const TableRow kTable[] = {
    {Model::PlaneStress, "constant", 9.0, 4.0 * kPi / 9.0},
    {Model::PlaneStress, "conical", 36.0, 5.0 * kPi / 9.0},
    {Model::PlaneStrain, "constant", 48.0 / 5.0, 5.0 * kPi / 12.0},
    {Model::PlaneStrain, "conical", 192.0 / 5.0, 25.0 * kPi / 48.0},
    {Model::ThreeD, "constant", 18.0, 5.0 / 9.0},
    {Model::ThreeD, "conical", 90.0, 2.0 / 3.0},
};

// the modulus the row is written with: E in 2D, the bulk modulus at nu = 1/4 in 3D
double table_modulus(const TableRow &row, double youngs)
{
  return row.model == Model::ThreeD ? youngs / (3.0 * (1.0 - 2.0 * 0.25)) : youngs;
}

double table_c0(const TableRow &row, double youngs, double delta, double thickness)
{
  const double volume_scale =
      row.model == Model::ThreeD ? std::pow(delta, 4) : thickness * std::pow(delta, 3);
  return row.c_factor * table_modulus(row, youngs) / (kPi * volume_scale);
}

double table_s0(const TableRow &row, double youngs, double g0, double delta)
{
  return std::sqrt(row.s_factor * g0 / (table_modulus(row, youngs) * delta));
}

const Model kModels[] = {Model::PlaneStress, Model::PlaneStrain, Model::ThreeD};
const char *const kKernelNames[] = {"constant", "conical"};

}    // namespace

TEST(BondConstants, MatchTheReferenceTableForEveryRow)
{
  // h != 1 so that a missing or inverted thickness factor shows; two materials so that
  // a wrong power of E, G0 or delta shows
  struct Inputs {
    double youngs, g0, delta, thickness;
  };
  const Inputs inputs[] = {{kGlassE, kGlassG0, kGlassDelta, 2.5e-3}, {3.0e6, 120.0, 0.04, 7.0}};
  for (const TableRow &row : kTable) {
    for (const Inputs &in : inputs) {
      SCOPED_TRACE(std::string(pdfrac::model_name(row.model)) + " " + row.kernel +
                   " delta=" + std::to_string(in.delta));
      const BondConstants bc = pdfrac::bond_constants(row.model, kernel(row.kernel), in.youngs,
                                                      in.g0, in.delta, in.thickness);
      EXPECT_LT(relative_error(bc.c0, table_c0(row, in.youngs, in.delta, in.thickness)), 1.0e-12);
      EXPECT_LT(relative_error(bc.s0, table_s0(row, in.youngs, in.g0, in.delta)), 1.0e-12);
    }
  }
}

// in 2D the node volume carries h, so c0 ~ 1/h and s0 does not depend on h; 3D ignores it
TEST(BondConstants, ThicknessScalesTheMicromodulusIn2DOnly)
{
  for (const char *name : kKernelNames) {
    for (Model model : kModels) {
      SCOPED_TRACE(std::string(pdfrac::model_name(model)) + " " + name);
      const BondConstants thin =
          pdfrac::bond_constants(model, kernel(name), kGlassE, kGlassG0, kGlassDelta, 1.0);
      const BondConstants thick =
          pdfrac::bond_constants(model, kernel(name), kGlassE, kGlassG0, kGlassDelta, 4.0);
      const double expected_ratio = pdfrac::model_dimension(model) == 2 ? 4.0 : 1.0;
      EXPECT_NEAR(thin.c0 / thick.c0, expected_ratio, 1.0e-12);
      EXPECT_NEAR(thin.s0 / thick.s0, 1.0, 1.0e-12);
    }
  }
}

// the reference's example, stated to 4 significant digits
TEST(BondConstants, SodaLimeGlassCriticalStretch)
{
  const BondConstants constant = pdfrac::bond_constants(Model::PlaneStress, kernel("constant"),
                                                        kGlassE, kGlassG0, kGlassDelta, 1.0);
  const BondConstants conical = pdfrac::bond_constants(Model::PlaneStress, kernel("conical"),
                                                       kGlassE, kGlassG0, kGlassDelta, 1.0);
  EXPECT_NEAR(constant.s0, 2.715e-4, 0.5e-7);
  EXPECT_NEAR(conical.s0, 3.035e-4, 0.5e-7);
}

TEST(BondConstants, FractureEnergyInvertsBondConstants)
{
  for (const char *name : kKernelNames) {
    for (Model model : kModels) {
      for (double thickness : {1.0, 3.0e-3}) {
        SCOPED_TRACE(std::string(pdfrac::model_name(model)) + " " + name);
        const BondConstants bc =
            pdfrac::bond_constants(model, kernel(name), kGlassE, kGlassG0, kGlassDelta, thickness);
        const double g0 =
            pdfrac::fracture_energy(model, kernel(name), bc.c0, bc.s0, kGlassDelta, thickness);
        EXPECT_LT(relative_error(g0, kGlassG0), 1.0e-12);
      }
    }
  }
}

TEST(Material, ForcedPoissonRatios)
{
  EXPECT_DOUBLE_EQ(pdfrac::forced_poisson_ratio(Model::PlaneStress), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(pdfrac::forced_poisson_ratio(Model::PlaneStrain), 0.25);
  EXPECT_DOUBLE_EQ(pdfrac::forced_poisson_ratio(Model::ThreeD), 0.25);
}

TEST(Material, ModelNamesAndDimensions)
{
  EXPECT_STREQ(pdfrac::model_name(Model::PlaneStress), "plane/stress");
  EXPECT_STREQ(pdfrac::model_name(Model::PlaneStrain), "plane/strain");
  EXPECT_STREQ(pdfrac::model_name(Model::ThreeD), "3d");
  EXPECT_EQ(pdfrac::model_dimension(Model::PlaneStress), 2);
  EXPECT_EQ(pdfrac::model_dimension(Model::PlaneStrain), 2);
  EXPECT_EQ(pdfrac::model_dimension(Model::ThreeD), 3);
}

// W = lambda/2 (tr eps)^2 + mu eps:eps with eps = eps I (2D: in-plane), or for plane stress
// W = 1/2 sigma:eps with sigma = E/(1-nu) eps I: at the forced nu this is
// 1.5 E eps^2 (plane stress), 1.6 E eps^2 (plane strain), 3 E eps^2 (3D)
TEST(Material, ClassicalIsotropicEnergyAtTheForcedPoissonRatio)
{
  const double youngs = 5.0e9, eps = 2.0e-3;
  EXPECT_NEAR(pdfrac::classical_isotropic_energy(Model::PlaneStress, youngs, eps),
              1.5 * youngs * eps * eps, 1.0e-12 * youngs * eps * eps);
  EXPECT_NEAR(pdfrac::classical_isotropic_energy(Model::PlaneStrain, youngs, eps),
              1.6 * youngs * eps * eps, 1.0e-12 * youngs * eps * eps);
  EXPECT_NEAR(pdfrac::classical_isotropic_energy(Model::ThreeD, youngs, eps),
              3.0 * youngs * eps * eps, 1.0e-12 * youngs * eps * eps);
}

namespace {

// composite Simpson on [a,b] with n (even) intervals
template <class F> double simpson(F f, double a, double b, int n)
{
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

// small strain tensor (symmetric, only the in-plane part used in 2D)
struct Strain {
  double xx, yy, zz, xy, xz, yz;
};

// bond stretch under the homogeneous small strain: s = n . eps . n
double stretch(const Strain &e, double nx, double ny, double nz)
{
  return e.xx * nx * nx + e.yy * ny * ny + e.zz * nz * nz +
         2.0 * (e.xy * nx * ny + e.xz * nx * nz + e.yz * ny * nz);
}

// continuum PD strain energy density W = 1/2 int_H 1/2 c(xi) s^2 xi dV
double pd_energy(Model model, const Kernel &k, const BondConstants &bc, double delta,
                 double thickness, const Strain &e)
{
  const int nr = 400, nphi = 64, nmu = 200;
  auto c_xi = [&](double xi) { return bc.c0 * k.shape(xi / delta); };
  if (model != Model::ThreeD) {
    // dV = h xi dxi dtheta; trapezoid in theta is spectrally accurate for a periodic integrand
    double angular = 0.0;
    for (int i = 0; i < nphi; ++i) {
      const double th = 2.0 * kPi * i / nphi;
      const double s = stretch(e, std::cos(th), std::sin(th), 0.0);
      angular += s * s * 2.0 * kPi / nphi;
    }
    auto radial = [&](double xi) { return 0.5 * c_xi(xi) * xi * thickness * xi; };
    return 0.5 * angular * simpson(radial, 0.0, delta, nr);
  }
  // dV = xi^2 dxi dmu dphi, mu = cos(polar angle)
  auto over_mu = [&](double mu) {
    const double sn = std::sqrt(1.0 - mu * mu);
    double sum = 0.0;
    for (int i = 0; i < nphi; ++i) {
      const double ph = 2.0 * kPi * i / nphi;
      const double s = stretch(e, sn * std::cos(ph), sn * std::sin(ph), mu);
      sum += s * s * 2.0 * kPi / nphi;
    }
    return sum;
  };
  const double angular = simpson(over_mu, -1.0, 1.0, nmu);
  auto radial = [&](double xi) { return 0.5 * c_xi(xi) * xi * xi * xi; };
  return 0.5 * angular * simpson(radial, 0.0, delta, nr);
}

// classical W = 1/2 sigma:eps for the isotropic solid (E, nu) in the given model
double classical_energy(Model model, double youngs, double nu, const Strain &e)
{
  if (model == Model::PlaneStress) {
    const double f = youngs / (1.0 - nu * nu);
    const double sxx = f * (e.xx + nu * e.yy), syy = f * (e.yy + nu * e.xx);
    const double sxy = youngs / (1.0 + nu) * e.xy;
    return 0.5 * (sxx * e.xx + syy * e.yy + 2.0 * sxy * e.xy);
  }
  const double lambda = youngs * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double mu = youngs / (2.0 * (1.0 + nu));
  if (model == Model::PlaneStrain) {
    const double tr = e.xx + e.yy;
    return 0.5 * lambda * tr * tr + mu * (e.xx * e.xx + e.yy * e.yy + 2.0 * e.xy * e.xy);
  }
  const double tr = e.xx + e.yy + e.zz;
  return 0.5 * lambda * tr * tr + mu * (e.xx * e.xx + e.yy * e.yy + e.zz * e.zz +
                                        2.0 * (e.xy * e.xy + e.xz * e.xz + e.yz * e.yz));
}

}    // namespace

// bond constants match only the isotropic energy; that a bond-based solid then has the
// full classical stiffness for *any* strain holds only at nu = 1/3 (2D plane stress) or
// 1/4: checked on uniaxial, shear and mixed strains, with the Poisson ratios of the
// table written here, not taken from the code
TEST(Material, ContinuumEnergyMatchesClassicalForAnyStrainAtTheForcedPoissonRatio)
{
  const Strain strains[] = {{1.0e-3, 0, 0, 0, 0, 0},
                            {0, 0, 0, 1.0e-3, 0, 0},
                            {1.0e-3, -4.0e-4, 0, 2.5e-4, 0, 0},
                            {2.0e-4, 0, -7.0e-4, 0, 3.0e-4, 1.0e-4}};
  struct Case {
    Model model;
    double nu;
  };
  const Case cases[] = {
      {Model::PlaneStress, 1.0 / 3.0}, {Model::PlaneStrain, 0.25}, {Model::ThreeD, 0.25}};
  const double thickness = 2.0e-3;
  for (const Case &cs : cases) {
    for (const char *name : kKernelNames) {
      const BondConstants bc =
          pdfrac::bond_constants(cs.model, kernel(name), kGlassE, kGlassG0, kGlassDelta, thickness);
      for (const Strain &e : strains) {
        if (cs.model != Model::ThreeD && (e.zz != 0.0 || e.xz != 0.0 || e.yz != 0.0)) continue;
        SCOPED_TRACE(std::string(pdfrac::model_name(cs.model)) + " " + name +
                     " exx=" + std::to_string(e.xx) + " exy=" + std::to_string(e.xy));
        const double w_pd = pd_energy(cs.model, kernel(name), bc, kGlassDelta, thickness, e);
        const double w_classical = classical_energy(cs.model, kGlassE, cs.nu, e);
        EXPECT_LT(relative_error(w_pd, w_classical), 1.0e-8);
      }
    }
  }
}

namespace {

// G = work to break every bond crossing a unit area of a plane, from its definition:
// nodes at depth z below the plane, bonds of length xi reaching above it;
//   2D: the arc above the line is 2 arccos(z/xi) of the circle, dV = h xi dxi dtheta,
//       per unit crack area (length x h) the source volume is dz
//   3D: the cap above the plane has solid angle 2 pi (1 - z/xi), dV = xi^2 dxi dOmega
// each broken bond stores w = 1/2 c(xi) s0^2 xi; midpoint rule in z and xi on z < xi < delta
double fracture_energy_by_definition(Model model, const Kernel &k, const BondConstants &bc,
                                     double delta, double thickness)
{
  const int n = 1500;
  const double h = delta / n;
  double sum = 0.0;
  for (int iz = 0; iz < n; ++iz) {
    const double z = (iz + 0.5) * h;
    for (int ix = iz; ix < n; ++ix) {
      // the cell ix == iz straddles xi = z: integrate it over its part above z only
      const double lo = ix == iz ? z : ix * h, hi = (ix + 1) * h;
      const double xi = 0.5 * (lo + hi), width = hi - lo;
      const double w = 0.5 * bc.c0 * k.shape(xi / delta) * bc.s0 * bc.s0 * xi;
      const double dv = model == Model::ThreeD ? 2.0 * kPi * (1.0 - z / xi) * xi * xi
                                               : 2.0 * std::acos(z / xi) * thickness * xi;
      sum += w * dv * width * h;
    }
  }
  return sum;
}

}    // namespace

// the closed forms follow from eq. 2.13 of the seed after exchanging the integrals; here
// the fracture energy is integrated the other way, straight from its definition
TEST(Material, FractureEnergyMatchesItsGeometricDefinition)
{
  const double thickness = 2.0e-3;
  for (Model model : kModels) {
    for (const char *name : kKernelNames) {
      SCOPED_TRACE(std::string(pdfrac::model_name(model)) + " " + name);
      const BondConstants bc =
          pdfrac::bond_constants(model, kernel(name), kGlassE, kGlassG0, kGlassDelta, thickness);
      const double g =
          fracture_energy_by_definition(model, kernel(name), bc, kGlassDelta, thickness);
      EXPECT_LT(relative_error(g, kGlassG0), 2.0e-5);
    }
  }
}
