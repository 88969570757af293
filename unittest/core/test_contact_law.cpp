/* contact laws: each law's force against its analytic formula, its energy the integral of
   its force, the node shares, the registry, and the projectile's shell with any law */

#include "core/contact_law.h"
#include "core/rigid_sphere.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using pdfrac::ContactBodies;
using pdfrac::ContactChoice;
using pdfrac::ContactLaw;
using pdfrac::find_contact_law;

namespace {

const ContactLaw &law(const char *name)
{
  const ContactLaw *l = find_contact_law(name);
  if (!l) ADD_FAILURE() << "contact law " << name << " not registered";
  static const ContactLaw none{};
  return l ? *l : none;
}

// two nodes of 1 mm glass-like values: volumes, micromodulus, horizon, R_eff = dx / 4
const ContactBodies kBodies{1.0e-9, 2.0e-9, 1.6e22, 3.0e-3, 0.25e-3};

// integral_0^x F by 200-panel Simpson: the energy must be it
double integral_of_force(const ContactLaw &l, const double *c, const ContactBodies &b, double x)
{
  const int n = 200;
  const double h = x / n;
  double sum = l.force(c, b, 0.0) + l.force(c, b, x);
  for (int k = 1; k < n; k++) sum += (k % 2 ? 4.0 : 2.0) * l.force(c, b, k * h);
  return sum * h / 3.0;
}

}    // namespace

TEST(ContactLaw, RegistryListsEveryLawOnceInRestartOrder)
{
  const auto names = pdfrac::contact_law_names();
  ASSERT_EQ(names.size(), 4u);
  // restart files store the place: pmb must stay first (old files say 1 = pmb)
  EXPECT_EQ(names[0], "pmb");
  EXPECT_EQ(names[1], "linear");
  EXPECT_EQ(names[2], "hertz");
  EXPECT_EQ(names[3], "quadratic");
  for (int k = 0; k < (int) names.size(); k++) {
    const ContactLaw *l = find_contact_law(names[k]);
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(pdfrac::contact_law_index(l), k);
    EXPECT_EQ(pdfrac::contact_law_at(k), l);
  }
  EXPECT_EQ(find_contact_law("glue"), nullptr);
  EXPECT_EQ(pdfrac::contact_law_at(-1), nullptr);
  EXPECT_EQ(pdfrac::contact_law_at(4), nullptr);
  EXPECT_EQ(pdfrac::contact_law_index(nullptr), -1);
}

TEST(ContactLaw, DeclaresItsCoefficients)
{
  EXPECT_EQ(law("pmb").ncoeffs, 0);
  EXPECT_TRUE(law("pmb").from_micromodulus);
  EXPECT_EQ(law("linear").ncoeffs, 1);
  EXPECT_EQ(std::string(law("linear").coeff_name[0]), "k");
  EXPECT_EQ(law("hertz").ncoeffs, 1);
  EXPECT_EQ(std::string(law("hertz").coeff_name[0]), "E*");
  EXPECT_TRUE(law("hertz").uses_radius);
  EXPECT_EQ(std::string(law("quadratic").coeff_name[0]), "K");
  for (const char *name : {"linear", "hertz", "quadratic"}) {
    EXPECT_FALSE(law(name).from_micromodulus) << name;
    EXPECT_TRUE(pdfrac::contact_coeff_valid(law(name), 0, 1.0e9)) << name;
    for (double bad : {0.0, -1.0, (double) INFINITY, (double) NAN})
      EXPECT_FALSE(pdfrac::contact_coeff_valid(law(name), 0, bad)) << name << " " << bad;
    EXPECT_FALSE(pdfrac::contact_coeff_valid(law(name), 1, 1.0)) << name;    // no second one
  }
}

TEST(ContactLaw, PmbForceIsPeriPmbs)
{
  const ContactBodies &b = kBodies;
  const double x = 1.0e-5;
  EXPECT_NEAR(law("pmb").force(nullptr, b, x), 15.0 * b.c0 * b.vi * b.vj * x / b.horizon,
              1e-14 * 15.0 * b.c0 * b.vi * b.vj * x / b.horizon);
  // the node share in peri/pmb's order of products, bit for bit
  EXPECT_EQ(law("pmb").force_density(nullptr, b, x), (15.0 * b.c0 * b.vj) * (x / b.horizon));
  const double fd = law("pmb").force_density(nullptr, b, x);
  EXPECT_EQ(law("pmb").energy_density(nullptr, b, x, fd), 0.25 * fd * x);
}

TEST(ContactLaw, LinearForceIsStiffnessTimesOverlap)
{
  const double k[1] = {3.0e7};
  for (double x : {1.0e-7, 1.0e-5, 2.0e-4}) {
    EXPECT_DOUBLE_EQ(law("linear").force(k, kBodies, x), 3.0e7 * x);
    EXPECT_DOUBLE_EQ(law("linear").energy(k, kBodies, x), 0.5 * 3.0e7 * x * x);
  }
}

TEST(ContactLaw, HertzForceIsFourThirdsEStarRootRTimesOverlapToThreeHalves)
{
  const double e[1] = {3.9e10};    // glass on glass: E / (2 (1 - nu^2)), E = 72 GPa, nu = 0.22
  for (double x : {1.0e-7, 1.0e-5, 2.0e-4}) {
    const double f = 4.0 / 3.0 * 3.9e10 * std::sqrt(kBodies.r_eff) * std::pow(x, 1.5);
    EXPECT_NEAR(law("hertz").force(e, kBodies, x), f, 1e-14 * f) << "x = " << x;
    const double u = 8.0 / 15.0 * 3.9e10 * std::sqrt(kBodies.r_eff) * std::pow(x, 2.5);
    EXPECT_NEAR(law("hertz").energy(e, kBodies, x), u, 1e-14 * u) << "x = " << x;
  }
  // F scales with sqrt(R_eff)
  ContactBodies b4 = kBodies;
  b4.r_eff *= 4.0;
  EXPECT_NEAR(law("hertz").force(e, b4, 1e-5), 2.0 * law("hertz").force(e, kBodies, 1e-5),
              1e-14 * law("hertz").force(e, b4, 1e-5));
}

TEST(ContactLaw, QuadraticIsTheOldPenaltyBitForBit)
{
  const double K[1] = {1.0e10};
  for (double x : {1.0e-6, 5.0e-5, 2.0e-4}) {
    EXPECT_EQ(law("quadratic").force(K, kBodies, x), 1.0e10 * x * x);
    EXPECT_EQ(law("quadratic").energy(K, kBodies, x), 1.0e10 * x * x * x / 3.0);
  }
}

// U(x) = integral_0^x F, F = dU/dx, and U(0) = F(0) = 0, for every law
TEST(ContactLaw, EnergyIsTheIntegralOfTheForce)
{
  const double c[1] = {2.0e9};
  for (const auto &name : pdfrac::contact_law_names()) {
    const ContactLaw &l = law(name.c_str());
    EXPECT_EQ(l.force(c, kBodies, 0.0), 0.0) << name;
    EXPECT_EQ(l.energy(c, kBodies, 0.0), 0.0) << name;
    for (double x : {1.0e-6, 3.0e-5, 2.0e-4}) {
      const double u = l.energy(c, kBodies, x);
      EXPECT_GT(u, 0.0) << name;
      EXPECT_NEAR(u, integral_of_force(l, c, kBodies, x), 1e-7 * u) << name << " x = " << x;
      const double eps = 1e-4 * x;
      const double dudx =
          (l.energy(c, kBodies, x + eps) - l.energy(c, kBodies, x - eps)) / (2 * eps);
      EXPECT_NEAR(dudx, l.force(c, kBodies, x), 1e-7 * l.force(c, kBodies, x)) << name;
    }
  }
}

// the node shares: F / V_i and U / (2 V_i), so that V_i f_i = V_j f_j = F and the two
// halves make U
TEST(ContactLaw, NodeSharesGoByVolume)
{
  const double c[1] = {2.0e9};
  const ContactBodies bj{kBodies.vj, kBodies.vi, kBodies.c0, kBodies.horizon, kBodies.r_eff};
  for (const auto &name : pdfrac::contact_law_names()) {
    const ContactLaw &l = law(name.c_str());
    const double x = 2.0e-5, F = l.force(c, kBodies, x), U = l.energy(c, kBodies, x);
    const double fi = l.force_density(c, kBodies, x), fj = l.force_density(c, bj, x);
    EXPECT_NEAR(fi * kBodies.vi, F, 1e-14 * F) << name;
    EXPECT_NEAR(fj * kBodies.vj, F, 1e-14 * F) << name;
    const double ei = l.energy_density(c, kBodies, x, fi), ej = l.energy_density(c, bj, x, fj);
    EXPECT_NEAR(ei * kBodies.vi + ej * kBodies.vj, U, 1e-14 * U) << name;
  }
}

// the energy continued with the force held: U(x) + F(x) e, for every law
TEST(ContactLaw, EnergyContinuedLinearly)
{
  const double c[1] = {2.0e9};
  for (const auto &name : pdfrac::contact_law_names()) {
    const ContactLaw &l = law(name.c_str());
    const double x = 2.0e-5, e = 7.0e-6;
    const double want = l.energy(c, kBodies, x) + l.force(c, kBodies, x) * e;
    EXPECT_NEAR(l.energy_continued(c, kBodies, x, 0.0), l.energy(c, kBodies, x), 1e-14 * want)
        << name;
    EXPECT_NEAR(l.energy_continued(c, kBodies, x, e), want, 1e-14 * want) << name;
  }
}

TEST(ContactLaw, EffectiveRadiusOfTwoNodesIsAQuarterSpacing)
{
  EXPECT_DOUBLE_EQ(pdfrac::effective_radius(0.5e-3, 0.5e-3), 0.25e-3);
  EXPECT_DOUBLE_EQ(pdfrac::effective_radius(1.0, 3.0), 0.75);
}

// the projectile's shell with the Hertz law: F = 4/3 E* sqrt(R + h) (R + h - d)^(3/2) in
// the shell, F(h) inside the sphere, the energy its potential
TEST(ContactLaw, ShellWithHertz)
{
  const double R = 2.5e-3, h = 2.0e-4, E = 5.0e10;
  const ContactChoice hz{find_contact_law("hertz"), {E, 0.0}};
  EXPECT_EQ(pdfrac::shell_penalty_force(hz, R + h, R, h), 0.0);
  EXPECT_EQ(pdfrac::shell_penalty_force(hz, R + 2 * h, R, h), 0.0);
  EXPECT_EQ(pdfrac::shell_penalty_energy(hz, R + 2 * h, R, h), 0.0);
  const double d = R + 0.3 * h, x = R + h - d;
  const double f = 4.0 / 3.0 * E * std::sqrt(R + h) * std::pow(x, 1.5);
  EXPECT_NEAR(pdfrac::shell_penalty_force(hz, d, R, h), f, 1e-12 * f);
  const double fh = 4.0 / 3.0 * E * std::sqrt(R + h) * std::pow(h, 1.5);
  EXPECT_NEAR(pdfrac::shell_penalty_force(hz, R, R, h), fh, 1e-12 * fh);
  EXPECT_NEAR(pdfrac::shell_penalty_force(hz, 0.9 * R, R, h), fh, 1e-12 * fh);
  for (double dd : {R + 0.7 * h, R + 0.2 * h, 0.99 * R}) {
    const double eps = 1e-6 * h;
    const double dudd = (pdfrac::shell_penalty_energy(hz, dd + eps, R, h) -
                         pdfrac::shell_penalty_energy(hz, dd - eps, R, h)) /
                        (2 * eps);
    EXPECT_NEAR(-dudd, pdfrac::shell_penalty_force(hz, dd, R, h), 1e-6 * fh) << "d = " << dd;
  }
}

// the old form, penalty K h, is the quadratic law bit for bit
TEST(ContactLaw, ShellWithTheQuadraticLawIsTheOldPenalty)
{
  const double R = 2.5e-3, h = 2.0e-4, K = 1.0e10;
  for (double d : {R + 0.999 * h, R + 0.5 * h, R * (1.0 + 1e-15), R, R * (1.0 - 1e-15), 0.5 * R}) {
    const double gap = d > R ? R + h - d : h;
    EXPECT_EQ(pdfrac::shell_penalty_force(d, R, h, K), K * gap * gap) << d;
    const double u = d > R ? K * gap * gap * gap / 3.0 : K * h * h * (h / 3.0 + (R - d));
    EXPECT_EQ(pdfrac::shell_penalty_energy(d, R, h, K), u) << d;
  }
}
