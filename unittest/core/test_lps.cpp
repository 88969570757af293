/* the linear peridynamic solid (core/lps.h): moduli, influence functions, the energy
   density of bulk nodes of periodic grids under homogeneous strains against the classical
   one for many Poisson ratios, dilatation of shear and volumetric strains, Newton's third
   law, energy against forces by finite differences, the link to the bond-based model at
   its Poisson ratio, and the critical stretch against the separation work across a plane */

#include "core/lps.h"
#include "core/material.h"
#include "core/partial_volume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using pdfrac::Influence;
using pdfrac::LpsBond;
using pdfrac::LpsFractureRule;
using pdfrac::LpsModuli;
using pdfrac::Model;
using pdfrac::VolumeRule;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kYoungs = 72.0e9;
constexpr double kG0 = 3.8;
constexpr double kThickness = 2.5e-3;    // 2D node volume = area * h; h cancels in the LPS

const Influence &influence(const char *name)
{
  const Influence *f = pdfrac::find_influence(name);
  if (!f) ADD_FAILURE() << "influence function " << name << " not registered";
  static const Influence none{"none", nullptr};
  return f ? *f : none;
}

double relative_error(double value, double exact)
{
  return std::fabs(value - exact) / std::fabs(exact);
}

struct Vec3 {
  double x, y, z;
};

double norm(const Vec3 &v)
{
  return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

// small strain tensor; only xx, yy, xy used in 2D
struct Strain {
  double xx, yy, zz, xy, xz, yz;
};

Vec3 deform(const Strain &e, const Vec3 &v)
{
  return {v.x + e.xx * v.x + e.xy * v.y + e.xz * v.z, v.y + e.xy * v.x + e.yy * v.y + e.yz * v.z,
          v.z + e.xz * v.x + e.yz * v.y + e.zz * v.z};
}

// classical W = kappa/2 (tr eps)^2 + G eps_dev : eps_dev in d dimensions, written from
// lambda and mu (plane stress: the reduced lambda* = 2 lambda mu / (lambda + 2 mu))
double classical_energy(Model model, double youngs, double nu, const Strain &e)
{
  const double mu = youngs / (2.0 * (1.0 + nu));
  double lambda = youngs * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  if (model == Model::PlaneStress) lambda = youngs * nu / (1.0 - nu * nu);
  if (model != Model::ThreeD) {
    const double tr = e.xx + e.yy;
    return 0.5 * lambda * tr * tr + mu * (e.xx * e.xx + e.yy * e.yy + 2.0 * e.xy * e.xy);
  }
  const double tr = e.xx + e.yy + e.zz;
  return 0.5 * lambda * tr * tr + mu * (e.xx * e.xx + e.yy * e.yy + e.zz * e.zz +
                                        2.0 * (e.xy * e.xy + e.xz * e.xz + e.yz * e.yz));
}

// ---- a periodic simple-cubic (3D) or square (2D) node set ----

struct Neighbour {
  int j;
  Vec3 xi;                // reference bond vector, minimum image
  double r0;              // |xi|
  double weight;          // partial-volume factor
  double omega_factor;    // the isotropy correction's 1 + c q (1 without it)
};

struct PeriodicGrid {
  Model model;
  int n;    // nodes per side
  double dx, delta, volume;
  std::vector<Vec3> x;
  std::vector<std::vector<Neighbour>> family;

  bool three_d() const { return model == Model::ThreeD; }
  double side() const { return n * dx; }

  // minimum image of a difference of positions
  Vec3 wrap(Vec3 d) const
  {
    const double L = side();
    d.x -= L * std::round(d.x / L);
    d.y -= L * std::round(d.y / L);
    if (three_d()) d.z -= L * std::round(d.z / L);
    return d;
  }
};

// delta = (m + 2e-4) dx as in LAMMPS's examples/peri (0.0015001 on a 0.0005 lattice), so
// that nodes at exactly m dx are in the family despite round-off; isotropic: with the
// cubic-grid isotropy correction of core/lps.h for the influence function omega
// (first_only: the family of node 0 only, enough for a bulk node's energy, as all nodes
// of the periodic grid are alike)
PeriodicGrid make_grid(Model model, int m, VolumeRule rule, double dx,
                       const Influence *isotropic = nullptr, bool first_only = false)
{
  PeriodicGrid g;
  g.model = model;
  g.dx = dx;
  g.delta = (m + 2.0e-4) * dx;
  const double cutoff = pdfrac::family_cutoff(rule, g.delta, dx);
  g.n = 2 * static_cast<int>(std::ceil(cutoff / dx)) + 2;    // no node twice in a family
  const int nz = g.three_d() ? g.n : 1;
  g.volume = g.three_d() ? dx * dx * dx : dx * dx * kThickness;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < g.n; ++j)
      for (int i = 0; i < g.n; ++i) g.x.push_back({i * dx, j * dx, k * dx});
  // families from the lattice offsets within reach, partners wrapped around the box
  const int reach = static_cast<int>(std::ceil(cutoff / dx));
  const int kreach = g.three_d() ? reach : 0;
  g.family.resize(g.x.size());
  auto index = [&](int i, int j, int k) {
    auto wrap = [&](int v) { return ((v % g.n) + g.n) % g.n; };
    return (g.three_d() ? wrap(k) * g.n * g.n : 0) + wrap(j) * g.n + wrap(i);
  };
  for (int k = 0; k < (first_only ? 1 : nz); ++k)
    for (int j = 0; j < (first_only ? 1 : g.n); ++j)
      for (int i = 0; i < (first_only ? 1 : g.n); ++i)
        for (int c = -kreach; c <= kreach; ++c)
          for (int b = -reach; b <= reach; ++b)
            for (int a = -reach; a <= reach; ++a) {
              if (a == 0 && b == 0 && c == 0) continue;
              const Vec3 d = {a * dx, b * dx, c * dx};
              const double r0 = norm(d);
              const double w = pdfrac::volume_fraction(rule, r0, g.delta, dx);
              if (w > 0.0)
                g.family[index(i, j, k)].push_back({index(i + a, j + b, k + c), d, r0, w, 1.0});
            }
  if (!isotropic) return g;
  const int dim = pdfrac::model_dimension(model);
  auto harmonic = [&](const Neighbour &nb) {
    return pdfrac::lps_cubic_harmonic(dim, nb.xi.x / nb.r0, nb.xi.y / nb.r0, nb.xi.z / nb.r0);
  };
  std::vector<double> coefficient(g.x.size());
  for (size_t a = 0; a < g.x.size(); ++a) {
    double sum_wq = 0.0, sum_wqq = 0.0;
    for (const Neighbour &nb : g.family[a]) {
      const double w = isotropic->value(nb.r0, g.delta) * nb.r0 * nb.r0 * g.volume * nb.weight;
      const double q = harmonic(nb);
      sum_wq += w * q;
      sum_wqq += w * q * q;
    }
    coefficient[a] = pdfrac::lps_isotropy_coefficient(sum_wq, sum_wqq);
  }
  if (first_only) std::fill(coefficient.begin(), coefficient.end(), coefficient[0]);
  for (size_t a = 0; a < g.x.size(); ++a)
    for (Neighbour &nb : g.family[a])
      nb.omega_factor =
          pdfrac::lps_isotropy_weight(0.5 * (coefficient[a] + coefficient[nb.j]), harmonic(nb));
  return g;
}

// the bonds of node i of the grid deformed by a homogeneous strain
std::vector<LpsBond> strained_family(const PeriodicGrid &g, int i, const Influence &omega,
                                     const Strain &e)
{
  std::vector<LpsBond> bonds;
  for (const Neighbour &nb : g.family[i]) {
    const double r = norm(deform(e, nb.xi));
    bonds.push_back(
        {nb.r0, r - nb.r0, nb.omega_factor * omega.value(nb.r0, g.delta), g.volume * nb.weight});
  }
  return bonds;
}

// W of node 0 (all nodes are alike) with m from its discrete family, as peri/lps
double bulk_energy(const PeriodicGrid &g, const LpsModuli &moduli, const Influence &omega,
                   const Strain &e)
{
  const std::vector<LpsBond> bonds = strained_family(g, 0, omega, e);
  const int n = static_cast<int>(bonds.size());
  const double m = pdfrac::lps_weighted_volume(bonds.data(), n);
  const double theta = pdfrac::lps_dilatation(moduli, bonds.data(), n, m);
  return pdfrac::lps_energy_density(moduli, bonds.data(), n, m, theta);
}

struct NamedStrain {
  const char *name;
  Strain e;
};

constexpr double kStrain = 1.0e-6;    // small: e = |y| - |xi| is the exact extension
const NamedStrain kStrains3D[] = {
    {"uniaxial", {kStrain, 0, 0, 0, 0, 0}},
    {"shear", {0, 0, 0, kStrain, 0, 0}},
    {"volumetric", {kStrain, kStrain, kStrain, 0, 0, 0}},
    {"mixed",
     {kStrain, -0.3 * kStrain, 0.2 * kStrain, 0.4 * kStrain, -0.25 * kStrain, 0.1 * kStrain}},
};
const NamedStrain kStrains2D[] = {
    {"uniaxial", {kStrain, 0, 0, 0, 0, 0}},
    {"shear", {0, 0, 0, kStrain, 0, 0}},
    {"volumetric", {kStrain, kStrain, 0, 0, 0, 0}},
    {"mixed", {kStrain, -0.3 * kStrain, 0, 0.4 * kStrain, 0, 0}},
};

const double kPoisson3D[] = {0.15, 0.22, 0.3, 0.37, 0.45};
// 2D: the same, the ends of the range, and the bond-based values
const double kPoisson2D[] = {-0.5, 0.0, 0.15, 0.22, 0.25, 0.3, 1.0 / 3.0, 0.37, 0.45, 0.49};

std::string label(Model model, const char *omega, VolumeRule rule, int m, double nu,
                  const char *strain)
{
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %s %s m=%d nu=%.3f %s", pdfrac::model_name(model), omega,
                pdfrac::volume_rule_name(rule), m, nu, strain);
  return buf;
}

// the largest |W_PD/W - 1| over the strains and Poisson ratios of a model, grid and
// influence function, each case asserted below bound
double worst_energy_error(Model model, int m, VolumeRule rule, const char *omega_name,
                          bool isotropic, double bound)
{
  const Influence &omega = influence(omega_name);
  const PeriodicGrid g = make_grid(model, m, rule, 1.0e-3 / m, isotropic ? &omega : nullptr, true);
  const bool three_d = model == Model::ThreeD;
  const double *nus = three_d ? kPoisson3D : kPoisson2D;
  const int nnu = three_d ? 5 : 10;
  const NamedStrain *strains = three_d ? kStrains3D : kStrains2D;
  double worst = 0.0;
  for (int a = 0; a < nnu; ++a) {
    const LpsModuli moduli = pdfrac::lps_moduli(model, kYoungs, nus[a]);
    for (int s = 0; s < 4; ++s) {
      const double w_pd = bulk_energy(g, moduli, omega, strains[s].e);
      const double w_cl = classical_energy(model, kYoungs, nus[a], strains[s].e);
      const double err = relative_error(w_pd, w_cl);
      worst = std::max(worst, err);
      EXPECT_LT(err, bound) << label(model, omega_name, rule, m, nus[a], strains[s].name)
                            << (isotropic ? " isotropic" : "");
    }
  }
  return worst;
}

}    // namespace

// ---- moduli ----

TEST(LpsModuli, BulkAndShearFromYoungsAndPoisson)
{
  const double nu = 0.22;
  const LpsModuli three = pdfrac::lps_moduli(Model::ThreeD, kYoungs, nu);
  const LpsModuli strain = pdfrac::lps_moduli(Model::PlaneStrain, kYoungs, nu);
  const LpsModuli stress = pdfrac::lps_moduli(Model::PlaneStress, kYoungs, nu);
  const double K = kYoungs / (3.0 * (1.0 - 2.0 * nu)), G = kYoungs / (2.0 * (1.0 + nu));
  const double lambda = K - 2.0 * G / 3.0;
  EXPECT_EQ(three.dimension, 3);
  EXPECT_EQ(strain.dimension, 2);
  EXPECT_EQ(stress.dimension, 2);
  EXPECT_LT(relative_error(three.kappa, K), 1e-14);
  EXPECT_LT(relative_error(three.shear, G), 1e-14);
  EXPECT_LT(relative_error(strain.kappa, lambda + G), 1e-14);
  // plane stress: lambda* = 2 lambda G / (lambda + 2G)
  EXPECT_LT(relative_error(stress.kappa, 2.0 * lambda * G / (lambda + 2.0 * G) + G), 1e-14);
  EXPECT_LT(relative_error(stress.shear, G), 1e-14);
}

// peri/lps's pair_coeff gives K and G: the same moduli as E and nu
TEST(LpsModuli, FromBulkAndShearAgreesWithYoungsAndPoisson)
{
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress}) {
    for (double nu : {0.0, 0.22, 0.37, 0.45}) {
      const double K = kYoungs / (3.0 * (1.0 - 2.0 * nu)), G = kYoungs / (2.0 * (1.0 + nu));
      const LpsModuli a = pdfrac::lps_moduli(model, kYoungs, nu);
      const LpsModuli b = pdfrac::lps_moduli_from_bulk_shear(model, K, G);
      EXPECT_LT(relative_error(b.kappa, a.kappa), 1e-13) << pdfrac::model_name(model) << nu;
      EXPECT_LT(relative_error(b.shear, a.shear), 1e-13);
    }
  }
}

// the force coefficients: 3K - 5G and 15G in 3D (Silling et al. 2007), 2 kappa - 4G and 8G
// in 2D; the first vanishes at the bond-based Poisson ratios
TEST(LpsModuli, ForceCoefficients)
{
  const LpsModuli three = pdfrac::lps_moduli_from_bulk_shear(Model::ThreeD, 5.0, 2.0);
  EXPECT_DOUBLE_EQ(pdfrac::lps_dilatation_coefficient(three), 5.0);
  EXPECT_DOUBLE_EQ(pdfrac::lps_deviatoric_coefficient(three), 30.0);
  LpsModuli two = pdfrac::lps_moduli(Model::PlaneStrain, 1.0, 0.3);
  EXPECT_DOUBLE_EQ(pdfrac::lps_dilatation_coefficient(two), 2.0 * two.kappa - 4.0 * two.shear);
  EXPECT_DOUBLE_EQ(pdfrac::lps_deviatoric_coefficient(two), 8.0 * two.shear);
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress}) {
    const LpsModuli bb = pdfrac::lps_moduli(model, kYoungs, pdfrac::forced_poisson_ratio(model));
    EXPECT_NEAR(pdfrac::lps_dilatation_coefficient(bb), 0.0, 1e-14 * kYoungs)
        << pdfrac::model_name(model);
  }
}

TEST(LpsModuli, AdmissiblePoissonRatios)
{
  EXPECT_TRUE(pdfrac::lps_poisson_admissible(Model::ThreeD, 0.45));
  EXPECT_FALSE(pdfrac::lps_poisson_admissible(Model::ThreeD, 0.5));
  EXPECT_FALSE(pdfrac::lps_poisson_admissible(Model::PlaneStrain, 0.5));
  EXPECT_TRUE(pdfrac::lps_poisson_admissible(Model::PlaneStress, 0.5));
  EXPECT_FALSE(pdfrac::lps_poisson_admissible(Model::PlaneStress, 0.6));
  EXPECT_FALSE(pdfrac::lps_poisson_admissible(Model::ThreeD, -1.0));
  EXPECT_TRUE(pdfrac::lps_poisson_admissible(Model::PlaneStress, -0.5));
}

// ---- influence functions ----

TEST(LpsInfluence, ValuesAndNames)
{
  const double delta = 2.0;
  EXPECT_DOUBLE_EQ(influence("inverse").value(0.5, delta), 2.0);
  EXPECT_DOUBLE_EQ(influence("inverse").value(0.0, delta), 1.0 / 2.2204e-16);    // peri/lps
  EXPECT_DOUBLE_EQ(influence("unit").value(1.3, delta), 1.0);
  EXPECT_DOUBLE_EQ(influence("conical").value(0.5, delta), 0.75);
  EXPECT_DOUBLE_EQ(influence("conical").value(2.5, delta), 0.0);
  EXPECT_DOUBLE_EQ(influence("gaussian").value(1.0, delta), std::exp(-0.25));
  EXPECT_EQ(pdfrac::find_influence("nope"), nullptr);
  const std::vector<std::string> names = pdfrac::influence_names();
  EXPECT_EQ(names.front(), "inverse");
  for (const std::string &n : names) EXPECT_NE(pdfrac::find_influence(n), nullptr) << n;
}

TEST(LpsInfluence, ContinuumWeightedVolumeClosedForms)
{
  const double d = 1.7e-3, h = kThickness;
  struct Case {
    Model model;
    const char *omega;
    double exact;
  };
  const Case cases[] = {
      {Model::ThreeD, "unit", 4.0 * kPi * std::pow(d, 5) / 5.0},
      {Model::ThreeD, "inverse", kPi * std::pow(d, 4)},
      {Model::ThreeD, "conical", 4.0 * kPi * std::pow(d, 5) / 30.0},
      {Model::PlaneStress, "unit", kPi * h * std::pow(d, 4) / 2.0},
      {Model::PlaneStrain, "inverse", 2.0 * kPi * h * std::pow(d, 3) / 3.0},
      {Model::PlaneStrain, "conical", 2.0 * kPi * h * std::pow(d, 4) / 20.0},
  };
  for (const Case &c : cases) {
    const double m = pdfrac::lps_weighted_volume_continuum(c.model, influence(c.omega), d, h);
    EXPECT_LT(relative_error(m, c.exact), 1e-13) << pdfrac::model_name(c.model) << " " << c.omega;
  }
}

// the discrete m of a bulk node against the continuum (the PMB partial volumes) is 10-14 %
// short (3D m = 3: 0.900, m = 4: 0.863; 2D 0.869, 0.880): peri/lps's partial volumes cut
// at delta; it uses the discrete m, which makes theta of an isotropic strain exact
TEST(LpsInfluence, DiscreteWeightedVolumeNearTheContinuum)
{
  for (Model model : {Model::ThreeD, Model::PlaneStress}) {
    for (int m : {3, 4}) {
      const PeriodicGrid g = make_grid(model, m, VolumeRule::PMB, 1.0e-3 / m, nullptr, true);
      const std::vector<LpsBond> bonds = strained_family(g, 0, influence("inverse"), Strain{});
      const double discrete = pdfrac::lps_weighted_volume(bonds.data(), (int) bonds.size());
      const double continuum =
          pdfrac::lps_weighted_volume_continuum(model, influence("inverse"), g.delta, kThickness);
      std::printf("[ lps      ] %s m=%d inverse pmb: m_discrete/m_continuum = %.4f\n",
                  pdfrac::model_name(model), m, discrete / continuum);
      EXPECT_LT(relative_error(discrete, continuum), 0.15);
    }
  }
}

// ---- dilatation ----

// e = |(1+eps) xi| - |xi| = eps |xi| exactly, so theta = d eps for any family
TEST(LpsDilatation, VolumetricStrainGivesTheTrace)
{
  const double eps = 3.0e-4;
  for (Model model : {Model::ThreeD, Model::PlaneStrain}) {
    for (const char *omega : {"inverse", "unit", "gaussian"}) {
      const PeriodicGrid g = make_grid(model, 3, VolumeRule::PMB, 1.0e-3 / 3, nullptr, true);
      const Strain e = {eps, eps, model == Model::ThreeD ? eps : 0.0, 0, 0, 0};
      const LpsModuli moduli = pdfrac::lps_moduli(model, kYoungs, 0.3);
      const std::vector<LpsBond> bonds = strained_family(g, 0, influence(omega), e);
      const double m = pdfrac::lps_weighted_volume(bonds.data(), (int) bonds.size());
      const double theta = pdfrac::lps_dilatation(moduli, bonds.data(), (int) bonds.size(), m);
      EXPECT_LT(relative_error(theta, moduli.dimension * eps), 1e-12)
          << pdfrac::model_name(model) << " " << omega;
    }
  }
}

// pure shear changes no volume: theta vanishes to first order (the exact extension leaves
// O(gamma^2)); a uniaxial strain gives theta = eps (the trace)
TEST(LpsDilatation, PureShearIsZeroAndUniaxialIsTheStrain)
{
  const double gamma = 1.0e-5;
  for (Model model : {Model::ThreeD, Model::PlaneStress}) {
    for (int m : {3, 4}) {
      const PeriodicGrid g = make_grid(model, m, VolumeRule::PMB, 1.0e-3 / m, nullptr, true);
      const LpsModuli moduli = pdfrac::lps_moduli(model, kYoungs, 0.22);
      for (const Strain &e : {Strain{0, 0, 0, gamma, 0, 0}, Strain{gamma, -gamma, 0, 0, 0, 0}}) {
        const std::vector<LpsBond> bonds = strained_family(g, 0, influence("inverse"), e);
        const double mi = pdfrac::lps_weighted_volume(bonds.data(), (int) bonds.size());
        const double theta = pdfrac::lps_dilatation(moduli, bonds.data(), (int) bonds.size(), mi);
        EXPECT_LT(std::fabs(theta), 4.0 * gamma * gamma) << pdfrac::model_name(model) << m;
      }
      const Strain uniaxial = {gamma, 0, 0, 0, 0, 0};
      const std::vector<LpsBond> bonds = strained_family(g, 0, influence("inverse"), uniaxial);
      const double mi = pdfrac::lps_weighted_volume(bonds.data(), (int) bonds.size());
      const double theta = pdfrac::lps_dilatation(moduli, bonds.data(), (int) bonds.size(), mi);
      EXPECT_LT(relative_error(theta, gamma), 1e-4) << pdfrac::model_name(model) << m;
    }
  }
}

TEST(LpsDilatation, NodeWithoutFamilyHasNone)
{
  const LpsModuli moduli = pdfrac::lps_moduli(Model::ThreeD, kYoungs, 0.3);
  EXPECT_EQ(pdfrac::lps_dilatation(moduli, nullptr, 0, 0.0), 0.0);
  EXPECT_EQ(pdfrac::lps_bond_force(moduli, 1e-3, 1e-3, 0.0, 1.0, 1.0, 1.0, 1e-3), 0.0);
  EXPECT_EQ(pdfrac::lps_bond_force(moduli, 1e-3, 1e-3, 1.0, 0.0, 1.0, 1.0, 1e-3), 0.0);
}

// ---- energy density of bulk nodes against the classical solid ----

// the formulas on a family without grid anisotropy: bonds on Gauss-Legendre shells and
// directions (3D: Gauss in cos(polar angle) x uniform azimuth; 2D: uniform angles), exact
// for the fourth moments. W equals 1/2 eps:C:eps for every Poisson ratio and strain, to
// the nonlinearity of the exact extension (strain 1e-6).
TEST(LpsEnergy, IsotropicFamilyGivesTheClassicalEnergyExactly)
{
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
  const double delta = 1.0e-3;
  const int shells = 8, nphi = 16;
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress}) {
    const bool three_d = model == Model::ThreeD;
    for (const char *omega_name : {"inverse", "unit", "gaussian"}) {
      const Influence &omega = influence(omega_name);
      // reference bonds and their volumes
      std::vector<Vec3> xi;
      std::vector<double> vol;
      for (int p = 0; p < shells; ++p)
        for (int k = 0; k < 5; ++k) {
          const double h = delta / shells, r = (p + 0.5 + 0.5 * gx[k]) * h, wr = 0.5 * h * gw[k];
          for (int a = 0; a < (three_d ? 5 : 1); ++a)
            for (int b = 0; b < nphi; ++b) {
              const double phi = 2.0 * kPi * (b + 0.5) / nphi;
              const double mu = three_d ? gx[a] : 0.0, sn = std::sqrt(1.0 - mu * mu);
              xi.push_back({r * sn * std::cos(phi), r * sn * std::sin(phi), r * mu});
              vol.push_back(three_d ? r * r * wr * gw[a] * 2.0 * kPi / nphi
                                    : kThickness * r * wr * 2.0 * kPi / nphi);
            }
        }
      const NamedStrain *strains = three_d ? kStrains3D : kStrains2D;
      for (double nu : kPoisson3D) {
        const LpsModuli moduli = pdfrac::lps_moduli(model, kYoungs, nu);
        for (int s = 0; s < 4; ++s) {
          std::vector<LpsBond> bonds;
          for (size_t j = 0; j < xi.size(); ++j) {
            const double r0 = norm(xi[j]);
            bonds.push_back(
                {r0, norm(deform(strains[s].e, xi[j])) - r0, omega.value(r0, delta), vol[j]});
          }
          const int n = static_cast<int>(bonds.size());
          const double m = pdfrac::lps_weighted_volume(bonds.data(), n);
          const double theta = pdfrac::lps_dilatation(moduli, bonds.data(), n, m);
          const double w = pdfrac::lps_energy_density(moduli, bonds.data(), n, m, theta);
          EXPECT_LT(relative_error(w, classical_energy(model, kYoungs, nu, strains[s].e)), 1e-5)
              << label(model, omega_name, VolumeRule::Full, 0, nu, strains[s].name);
          EXPECT_LT(relative_error(
                        m, pdfrac::lps_weighted_volume_continuum(model, omega, delta, kThickness)),
                    1e-10);
        }
      }
    }
  }
}

// the LPS W of a bulk node with m and theta from its discrete family (peri/lps's way) on
// periodic grids: theta is exact, the deviatoric part carries the cubic anisotropy of the
// grid's family. Worst |W/W_classical - 1| over the Poisson ratios (3D 0.15 ... 0.45, 2D
// -0.5 ... 0.49) and uniaxial, shear, volumetric and mixed strains, measured (%):
//
//   omega = 1/|xi|     3D pmb  3D hhb  2D pmb  2D hhb      (2D: plane strain / stress alike
//   m = 3               5.88    1.15    0.54    3.69        in shear, the worst case)
//   m = 4               1.63    0.11    0.90    0.89
//
// each case is asserted below its measured value + 0.05 %, the 1 % of the issue where it
// holds (2D pmb m = 3, 4; hhb m = 4)
TEST(LpsEnergy, BulkEnergyDensityOnGridsAsPeriLps)
{
  struct Case {
    Model model;
    VolumeRule rule;
    int m;
    double bound;
  };
  const Case cases[] = {
      {Model::ThreeD, VolumeRule::PMB, 3, 0.0593},
      {Model::ThreeD, VolumeRule::PMB, 4, 0.0168},
      {Model::ThreeD, VolumeRule::HHB, 3, 0.0120},
      {Model::ThreeD, VolumeRule::HHB, 4, 0.0100},
      {Model::PlaneStrain, VolumeRule::PMB, 3, 0.0100},
      {Model::PlaneStrain, VolumeRule::PMB, 4, 0.0100},
      {Model::PlaneStrain, VolumeRule::HHB, 3, 0.0374},
      {Model::PlaneStrain, VolumeRule::HHB, 4, 0.0100},
      {Model::PlaneStress, VolumeRule::PMB, 3, 0.0100},
      {Model::PlaneStress, VolumeRule::PMB, 4, 0.0100},
      {Model::PlaneStress, VolumeRule::HHB, 3, 0.0374},
      {Model::PlaneStress, VolumeRule::HHB, 4, 0.0100},
  };
  for (const Case &c : cases) {
    const double worst = worst_energy_error(c.model, c.m, c.rule, "inverse", false, c.bound);
    std::printf("[ lps      ] %-12s inverse %-3s m=%d: max |W/W_classical - 1| = %.3f %%\n",
                pdfrac::model_name(c.model), pdfrac::volume_rule_name(c.rule), c.m, 100.0 * worst);
  }
}

// with the isotropy correction of core/lps.h the fourth moment of a bulk family is
// isotropic and W is the classical one within 1 % (in fact to 1e-5) for every grid, m = 3
// to 6, both partial-volume rules, the influence functions and all Poisson ratios
TEST(LpsEnergy, BulkEnergyDensityWithTheIsotropyCorrectionWithinOnePercent)
{
  for (const char *omega : {"inverse", "unit", "gaussian", "conical"})
    for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress})
      for (VolumeRule rule : {VolumeRule::PMB, VolumeRule::HHB})
        for (int m : {3, 4, 5, 6}) {
          const double worst = worst_energy_error(model, m, rule, omega, true, 0.01);
          std::printf("[ lps      ] %-12s %-8s %-3s m=%d isotropic: max |W/W_cl - 1| = %.1e\n",
                      pdfrac::model_name(model), omega, pdfrac::volume_rule_name(rule), m, worst);
          EXPECT_LT(worst, 1e-4);
        }
}

// the correction's weights stay positive (no bond turns repulsive in the weighting)
TEST(LpsEnergy, IsotropyWeightsArePositive)
{
  for (Model model : {Model::ThreeD, Model::PlaneStress})
    for (VolumeRule rule : {VolumeRule::PMB, VolumeRule::HHB})
      for (int m : {3, 4, 5}) {
        const PeriodicGrid g = make_grid(model, m, rule, 1.0e-3 / m, &influence("inverse"), true);
        double lo = 1e300, hi = 0.0;
        for (const Neighbour &nb : g.family[0]) {
          lo = std::min(lo, nb.omega_factor);
          hi = std::max(hi, nb.omega_factor);
        }
        std::printf("[ lps      ] %-12s %-3s m=%d: isotropy weights in [%.3f, %.3f]\n",
                    pdfrac::model_name(model), pdfrac::volume_rule_name(rule), m, lo, hi);
        EXPECT_GT(lo, 0.2);
      }
}

// the continuum probe values are those of the classical solid
TEST(LpsEnergy, ContinuumProbeIsTheClassicalUniaxialEnergy)
{
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress})
    for (double nu : {0.15, 0.3, 0.45}) {
      const LpsModuli moduli = pdfrac::lps_moduli(model, kYoungs, nu);
      const pdfrac::LpsContinuumProbe p = pdfrac::lps_continuum_probe(moduli);
      EXPECT_EQ(p.dilatation_per_stretch, 1.0);
      const double w = classical_energy(model, kYoungs, nu, {1.0, 0, 0, 0, 0, 0});
      EXPECT_LT(relative_error(p.energy_per_stretch2, w), 1e-14) << pdfrac::model_name(model);
    }
}

// ---- the bond force ----

namespace {

// forces (per unit volume of each node), energy sum_i V_i W_i and theta of the whole grid
// at deformed positions y
struct GridState {
  std::vector<Vec3> force;
  std::vector<double> theta, m;
  double energy;
};

GridState evaluate(const PeriodicGrid &g, const LpsModuli &moduli, const Influence &omega,
                   const std::vector<Vec3> &y)
{
  const int n = static_cast<int>(g.x.size());
  GridState s;
  s.theta.assign(n, 0.0);
  s.m.assign(n, 0.0);
  s.force.assign(n, Vec3{0, 0, 0});
  s.energy = 0.0;
  std::vector<std::vector<LpsBond>> bonds(n);
  for (int i = 0; i < n; ++i) {
    for (const Neighbour &nb : g.family[i]) {
      const Vec3 d = g.wrap({y[nb.j].x - y[i].x, y[nb.j].y - y[i].y, y[nb.j].z - y[i].z});
      bonds[i].push_back({nb.r0, norm(d) - nb.r0, nb.omega_factor * omega.value(nb.r0, g.delta),
                          g.volume * nb.weight});
    }
    const int nb = static_cast<int>(bonds[i].size());
    s.m[i] = pdfrac::lps_weighted_volume(bonds[i].data(), nb);
    s.theta[i] = pdfrac::lps_dilatation(moduli, bonds[i].data(), nb, s.m[i]);
    s.energy +=
        g.volume * pdfrac::lps_energy_density(moduli, bonds[i].data(), nb, s.m[i], s.theta[i]);
  }
  for (int i = 0; i < n; ++i)
    for (size_t b = 0; b < g.family[i].size(); ++b) {
      const Neighbour &nb = g.family[i][b];
      const LpsBond &bond = bonds[i][b];
      const Vec3 d = g.wrap({y[nb.j].x - y[i].x, y[nb.j].y - y[i].y, y[nb.j].z - y[i].z});
      const double r = norm(d);
      const double t = pdfrac::lps_bond_force(moduli, s.theta[i], s.theta[nb.j], s.m[i], s.m[nb.j],
                                              bond.omega, bond.r0, bond.extension);
      // each bond is in both families: node i takes its own side only
      const double f = t * bond.volume / r;
      s.force[i].x += f * d.x;
      s.force[i].y += f * d.y;
      s.force[i].z += f * d.z;
    }
  return s;
}

std::vector<Vec3> jiggled(const PeriodicGrid &g, double amplitude, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  std::vector<Vec3> y = g.x;
  for (Vec3 &p : y) {
    p.x += u(rng);
    p.y += u(rng);
    if (g.three_d()) p.z += u(rng);
  }
  return y;
}

}    // namespace

// t_ij + t_ji is symmetric in (i, j) bit for bit, so a bond's two ends get equal and
// opposite forces; on a random deformation the total force vanishes to round-off
TEST(LpsForce, NewtonsThirdLawAndMomentum)
{
  const LpsModuli moduli = pdfrac::lps_moduli(Model::ThreeD, kYoungs, 0.37);
  EXPECT_EQ(pdfrac::lps_bond_force(moduli, 1.3e-3, -2.1e-4, 7.0e-12, 6.5e-12, 1.7e3, 6e-4, 3e-7),
            pdfrac::lps_bond_force(moduli, -2.1e-4, 1.3e-3, 6.5e-12, 7.0e-12, 1.7e3, 6e-4, 3e-7));
  for (Model model : {Model::ThreeD, Model::PlaneStrain}) {
    const PeriodicGrid g = make_grid(model, 3, VolumeRule::PMB, 1.0e-3 / 3);
    const LpsModuli mod = pdfrac::lps_moduli(model, kYoungs, 0.37);
    const std::vector<Vec3> y = jiggled(g, 1.0e-3 * g.dx, 7);
    const GridState s = evaluate(g, mod, influence("inverse"), y);
    Vec3 total{0, 0, 0};
    double scale = 0.0;
    for (size_t i = 0; i < y.size(); ++i) {
      const Vec3 f = {g.volume * s.force[i].x, g.volume * s.force[i].y, g.volume * s.force[i].z};
      total.x += f.x;
      total.y += f.y;
      total.z += f.z;
      scale += norm(f);
    }
    EXPECT_LT(norm(total), 1e-12 * scale) << pdfrac::model_name(model);
  }
}

// energy is the integral of force: V_i f_i = -dE/dy_i by central differences, for
// random deformations, 3D and 2D, at Poisson ratios off the bond-based one, with and
// without the isotropy correction
TEST(LpsForce, ForcesAreMinusTheEnergyGradient)
{
  struct Case {
    Model model;
    double nu;
    const char *omega;
    bool isotropic;
  };
  const Case cases[] = {{Model::ThreeD, 0.22, "inverse", false},
                        {Model::ThreeD, 0.45, "gaussian", false},
                        {Model::ThreeD, 0.37, "inverse", true},
                        {Model::PlaneStrain, 0.37, "inverse", false},
                        {Model::PlaneStress, 0.15, "unit", true}};
  for (const Case &c : cases) {
    const PeriodicGrid g = make_grid(c.model, 3, VolumeRule::PMB, 1.0e-3 / 3,
                                     c.isotropic ? &influence(c.omega) : nullptr);
    const LpsModuli moduli = pdfrac::lps_moduli(c.model, kYoungs, c.nu);
    std::vector<Vec3> y = jiggled(g, 2.0e-3 * g.dx, 11);
    const GridState s = evaluate(g, moduli, influence(c.omega), y);
    const double h = 1.0e-7 * g.dx;
    for (int i : {0, 5, 17}) {
      for (int axis = 0; axis < (g.three_d() ? 3 : 2); ++axis) {
        double *coord = axis == 0 ? &y[i].x : axis == 1 ? &y[i].y : &y[i].z;
        const double saved = *coord;
        *coord = saved + h;
        const double ep = evaluate(g, moduli, influence(c.omega), y).energy;
        *coord = saved - h;
        const double em = evaluate(g, moduli, influence(c.omega), y).energy;
        *coord = saved;
        const double fd = -(ep - em) / (2.0 * h);
        const Vec3 &f = s.force[i];
        const double analytic = g.volume * (axis == 0 ? f.x : axis == 1 ? f.y : f.z);
        EXPECT_LT(std::fabs(fd - analytic), 1e-5 * g.volume * norm(f))
            << pdfrac::model_name(c.model) << " node " << i << " axis " << axis;
      }
    }
  }
}

// at the bond-based Poisson ratio (3K = 5G in 3D, kappa = 2G in 2D) the LPS with
// omega = 1/|xi| and the continuum m is the constant-micromodulus bond model: t_ij + t_ji
// = c0 s with pd/bond's c0 (core/material.h)
TEST(LpsForce, IsTheBondBasedModelAtItsPoissonRatio)
{
  const pdfrac::Kernel *constant = pdfrac::find_kernel("constant");
  ASSERT_NE(constant, nullptr);
  const double delta = 1.0e-3, s = 2.0e-4, r0 = 0.6e-3;
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress}) {
    const LpsModuli moduli =
        pdfrac::lps_moduli(model, kYoungs, pdfrac::forced_poisson_ratio(model));
    const double m =
        pdfrac::lps_weighted_volume_continuum(model, influence("inverse"), delta, kThickness);
    const double omega = influence("inverse").value(r0, delta);
    // theta is arbitrary here: its coefficient vanishes
    const double t = pdfrac::lps_bond_force(moduli, 3e-4, -1e-4, m, m, omega, r0, s * r0);
    const pdfrac::BondConstants bc =
        pdfrac::bond_constants(model, *constant, kYoungs, kG0, delta, kThickness);
    EXPECT_LT(relative_error(t, bc.c0 * s), 1e-12) << pdfrac::model_name(model);
  }
}

// peri/lps's grouping of theta_i = (3 / m_i) sum gives the plain form's value
TEST(LpsForce, PeriOrderDilatationIsTheSame)
{
  const LpsModuli moduli = pdfrac::lps_moduli_from_bulk_shear(Model::ThreeD, 14.9e9, 8.94e9);
  const double sum = 2.1e-17, mi = 7.0e-12;
  EXPECT_LT(relative_error(pdfrac::lps_dilatation_peri_order(sum, mi),
                           pdfrac::lps_dilatation_from_sum(moduli, mi, sum)),
            1e-14);
  EXPECT_EQ(pdfrac::lps_dilatation_peri_order(sum, 0.0), 0.0);
}

// ---- critical stretch ----

namespace {

// theta(z)/s0 of the separated state (every bond crossing the plane at s0, the others
// unstretched) at depth z, integrated straight over the part of the horizon beyond the
// plane in Cartesian-like coordinates (3D: cylinder coordinates about the normal; 2D: the
// chord), midpoint rule; m from the same rule over the whole horizon
double crossing_dilatation_by_definition(Model model, const Influence &omega, double z,
                                         double delta)
{
  const int n = 200;
  const double h = delta / n;
  double m_cross = 0.0, m_full = 0.0;
  // height above the node, q in (-delta, delta); radius about the normal, rho
  for (int iq = 0; iq < 2 * n; ++iq) {
    const double q = -delta + (iq + 0.5) * h;
    const double reach = std::sqrt(std::max(0.0, delta * delta - q * q));
    const int nr = std::max(1, static_cast<int>(std::ceil(reach / h)));
    const double hr = reach / nr;
    for (int ir = 0; ir < nr; ++ir) {
      const double rho = (ir + 0.5) * hr;
      const double xi = std::sqrt(rho * rho + q * q);
      const double dv = model == Model::ThreeD ? 2.0 * kPi * rho * hr * h : 2.0 * hr * h;
      const double w = omega.value(xi, delta) * xi * xi * dv;
      m_full += w;
      if (q > z) m_cross += w;
    }
  }
  return pdfrac::model_dimension(model) * m_cross / m_full;
}

}    // namespace

// 3D, omega = 1/|xi|: m_cross/m = 1/2 - 2u/3 + u^4/6 (u = z/delta), so theta(0) = 3/2 s0
// and the separated state's dilatation coefficient is 9 int_0^1 (m_cross/m)^2 du = 26/45
TEST(LpsFracture, SeparatedStateClosedFormIn3D)
{
  for (double u : {0.0, 0.2, 0.5, 0.9}) {
    const double exact = 3.0 * (0.5 - 2.0 * u / 3.0 + std::pow(u, 4) / 6.0);
    EXPECT_NEAR(pdfrac::lps_crossing_dilatation(Model::ThreeD, influence("inverse"), u, 1.0), exact,
                1e-12)
        << "u = " << u;
  }
  const pdfrac::LpsFractureCoefficients c = pdfrac::lps_fracture_coefficients(
      LpsFractureRule::SeparatedState, Model::ThreeD, influence("inverse"));
  EXPECT_NEAR(c.pairwise, 3.0, 1e-10);
  EXPECT_NEAR(c.dilatation, 26.0 / 45.0, 1e-10);
}

// the core's quadrature of theta(z) against the definition integrated the other way
TEST(LpsFracture, CrossingDilatationMatchesItsDefinition)
{
  for (Model model : {Model::ThreeD, Model::PlaneStress})
    for (const char *omega : {"inverse", "unit", "gaussian"})
      for (double u : {0.0, 0.3, 0.7}) {
        const double core = pdfrac::lps_crossing_dilatation(model, influence(omega), u, 1.0);
        const double direct = crossing_dilatation_by_definition(model, influence(omega), u, 1.0);
        EXPECT_NEAR(core, direct, 2e-3 * pdfrac::model_dimension(model))
            << pdfrac::model_name(model) << " " << omega << " u=" << u;
      }
}

// Madenci & Oterkus's pairwise term (3G, 6G/pi) is the separation work of the bond-by-
// bond part of W, exactly; at the bond-based Poisson ratio their s0 is pd/bond's (which
// test_material checks against the separation work bond by bond)
TEST(LpsFracture, MadenciOterkusIsTheBondSeparationWorkAtTheBondBasedPoissonRatio)
{
  const pdfrac::Kernel *constant = pdfrac::find_kernel("constant");
  ASSERT_NE(constant, nullptr);
  const double delta = 1.0e-3;
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress}) {
    const pdfrac::LpsFractureCoefficients mo = pdfrac::lps_fracture_coefficients(
        LpsFractureRule::MadenciOterkus, model, influence("inverse"));
    const pdfrac::LpsFractureCoefficients sep = pdfrac::lps_fracture_coefficients(
        LpsFractureRule::SeparatedState, model, influence("inverse"));
    EXPECT_LT(relative_error(mo.pairwise, sep.pairwise), 1e-8) << pdfrac::model_name(model);
    const LpsModuli moduli =
        pdfrac::lps_moduli(model, kYoungs, pdfrac::forced_poisson_ratio(model));
    const double bond_s0 =
        pdfrac::bond_constants(model, *constant, kYoungs, kG0, delta, kThickness).s0;
    for (LpsFractureRule rule :
         {LpsFractureRule::MadenciOterkus, LpsFractureRule::SeparatedState}) {
      const double s0 =
          pdfrac::lps_critical_stretch(rule, moduli, influence("inverse"), kG0, delta);
      EXPECT_LT(relative_error(s0, bond_s0), 1e-8) << pdfrac::model_name(model);
      EXPECT_LT(
          relative_error(pdfrac::lps_fracture_energy(rule, moduli, influence("inverse"), s0, delta),
                         kG0),
          1e-12);
    }
  }
}

// the separated-state rule reproduces G0 by the work stored across a plane, computed here
// from its definition (theta(z) integrated straight, the pairwise part bond by bond as
// test_material's fracture_energy_by_definition); Madenci & Oterkus's dilatation term
// (3/4)^4 in 3D, 16/(9 pi^2) in 2D is their approximation of theta near the plane and
// differs from it: the table of s0 ratios is printed
TEST(LpsFracture, SeparatedStateReproducesG0ByTheSeparationWork)
{
  const double delta = 1.0e-3;
  const int nz = 120;
  const Influence &omega = influence("inverse");
  for (Model model : {Model::ThreeD, Model::PlaneStrain, Model::PlaneStress}) {
    const int d = pdfrac::model_dimension(model);
    std::vector<double> theta_per_s0(nz);
    for (int iz = 0; iz < nz; ++iz)
      theta_per_s0[iz] =
          crossing_dilatation_by_definition(model, omega, (iz + 0.5) * delta / nz, delta);
    for (double nu : {0.15, 0.22, 0.3, 0.37, 0.45}) {
      const LpsModuli moduli = pdfrac::lps_moduli(model, kYoungs, nu);
      const double s0 =
          pdfrac::lps_critical_stretch(LpsFractureRule::SeparatedState, moduli, omega, kG0, delta);
      // G = int_{-delta}^{delta} [ (kappa - (d+2)G/d) theta^2/2 + pairwise part ] dz; the
      // pairwise part of a node at depth z is (B/2m) s0^2 m_cross(z) = (B/2d) s0^2 theta/s0
      const double a = moduli.kappa - (d + 2.0) * moduli.shear / d;
      const double b = pdfrac::lps_deviatoric_coefficient(moduli);
      double g = 0.0;
      for (int iz = 0; iz < nz; ++iz) {
        const double ts = theta_per_s0[iz];
        g += 2.0 * (0.5 * a * ts * ts + 0.5 * b / d * ts) * s0 * s0 * delta / nz;
      }
      EXPECT_LT(relative_error(g, kG0), 3e-3) << pdfrac::model_name(model) << " nu=" << nu;
      const double s0_mo =
          pdfrac::lps_critical_stretch(LpsFractureRule::MadenciOterkus, moduli, omega, kG0, delta);
      std::printf("[ lps      ] %-12s nu=%.2f: s0 separated %.5e, Madenci-Oterkus %.5e (ratio "
                  "%.4f)\n",
                  pdfrac::model_name(model), nu, s0, s0_mo, s0_mo / s0);
    }
  }
  const pdfrac::LpsFractureCoefficients c2 = pdfrac::lps_fracture_coefficients(
      LpsFractureRule::SeparatedState, Model::PlaneStress, influence("inverse"));
  std::printf("[ lps      ] 2D separated-state coefficients (inverse): pairwise %.6f (6/pi = "
              "%.6f), dilatation %.6f (Madenci-Oterkus 16/(9 pi^2) = %.6f)\n",
              c2.pairwise, 6.0 / kPi, c2.dilatation, 16.0 / (9.0 * kPi * kPi));
}
