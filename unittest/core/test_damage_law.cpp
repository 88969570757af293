/* damage laws: Silling's critical stretch, peri/pmb's per-node rule, the damage-raised and
   Weibull critical stretches, and the registry of the laws */

#include "core/damage_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

using pdfrac::CriticalStretch;
using pdfrac::PmbCriticalStretch;
using pdfrac::PmbUniformCriticalStretch;

TEST(CriticalStretch, BreaksStrictlyAboveTheCriticalStretch)
{
  const double s0 = 2.715e-4;
  EXPECT_FALSE(CriticalStretch::breaks(0.0, s0));
  EXPECT_FALSE(CriticalStretch::breaks(0.999 * s0, s0));
  EXPECT_FALSE(CriticalStretch::breaks(s0, s0));    // at s0 the bond still holds
  EXPECT_TRUE(CriticalStretch::breaks(s0 * (1.0 + 1e-12), s0));
  EXPECT_TRUE(CriticalStretch::breaks(10.0 * s0, s0));
  EXPECT_FALSE(CriticalStretch::breaks(-10.0 * s0, s0));    // compression never breaks
}

// Silling's rule: a bond stretched past s0 carries no force in that step
TEST(CriticalStretch, BreaksBeforeTheForceIsApplied)
{
  EXPECT_TRUE(CriticalStretch::breaks_before_force);
  EXPECT_FALSE(PmbCriticalStretch::breaks_before_force);    // peri/pmb: force, then break
}

TEST(PmbCriticalStretch, UsesTheSmallerNodeCriticalStretch)
{
  const double s0i = 1.0e-3, s0j = 2.0e-3;
  for (const bool swap : {false, true}) {
    const double a = swap ? s0j : s0i, b = swap ? s0i : s0j;
    EXPECT_FALSE(PmbCriticalStretch::breaks(0.9e-3, a, b));
    EXPECT_FALSE(PmbCriticalStretch::breaks(1.0e-3, a, b));    // strictly above, as in peri
    EXPECT_TRUE(PmbCriticalStretch::breaks(1.5e-3, a, b));     // above one, below the other
    EXPECT_TRUE(PmbCriticalStretch::breaks(2.5e-3, a, b));
  }
}

TEST(PmbCriticalStretch, NodeCandidateIsS00MinusAlphaTimesStretch)
{
  EXPECT_DOUBLE_EQ(PmbCriticalStretch::node_s0_candidate(5.0e-4, 0.0, 3.0e-4), 5.0e-4);
  EXPECT_DOUBLE_EQ(PmbCriticalStretch::node_s0_candidate(5.0e-4, 0.25, 4.0e-4), 4.0e-4);
  // a compressed bond raises the node's critical stretch
  EXPECT_DOUBLE_EQ(PmbCriticalStretch::node_s0_candidate(5.0e-4, 0.25, -4.0e-4), 6.0e-4);
}

// the node's s0 is the largest candidate over its bonds, i.e. s00 - alpha * s_min:
// the most compressed bond sets it (pd-reference.md section 2)
TEST(PmbCriticalStretch, NodeCriticalStretchIsSetByTheSmallestStretch)
{
  const double s00 = 5.0e-4, alpha = 0.25;
  const double stretches[] = {3.0e-4, -2.0e-4, 1.0e-4, -6.0e-4, 4.5e-4};
  double s0_node = PmbCriticalStretch::node_s0_candidate(s00, alpha, stretches[0]);
  for (double s : stretches)
    s0_node = std::max(s0_node, PmbCriticalStretch::node_s0_candidate(s00, alpha, s));
  EXPECT_DOUBLE_EQ(s0_node, s00 - alpha * (-6.0e-4));
}

// with one s00 and alpha for all bonds the loop keeps max(-s): the node s0 it gives must be
// the max of the candidates bit for bit, or compat pmb would drift from peri/pmb
TEST(PmbUniformCriticalStretch, NodeS0FromSmallestStretchIsTheLargestCandidateExactly)
{
  std::mt19937_64 gen(20261214);
  std::uniform_real_distribution<double> stretch(-3.0e-3, 3.0e-3), scale(0.01, 2.0);
  int differ = 0;
  for (int trial = 0; trial < 20000; trial++) {
    const double s00 = 5.0e-4 * scale(gen), alpha = 0.25 * scale(gen);
    double best = -DBL_MAX, neg_min = -DBL_MAX;
    for (int b = 0; b < 1 + trial % 40; b++) {
      // also tiny and subnormal-scale stretches, where rounding is closest to a tie
      const double s = (b % 7 == 3) ? stretch(gen) * 1e-12 : stretch(gen);
      best = std::max(best, PmbCriticalStretch::node_s0_candidate(s00, alpha, s));
      neg_min = std::max(neg_min, -s);
    }
    if (PmbUniformCriticalStretch::node_s0(s00, alpha, neg_min) != best) differ++;
  }
  EXPECT_EQ(differ, 0);
  // and it is the same law otherwise
  EXPECT_TRUE(PmbUniformCriticalStretch::tracks_node_s0);
  EXPECT_TRUE(PmbUniformCriticalStretch::tracks_min_stretch);
  EXPECT_FALSE(PmbCriticalStretch::tracks_min_stretch);
}

/* ----------------------------------------------------------------------
   the registry: one list of laws, from which the table and the loop's dispatch come
------------------------------------------------------------------------- */

using pdfrac::DamageLaw;
using pdfrac::DamageParam;
using pdfrac::DamageRaisedCriticalStretch;
using pdfrac::WeibullCriticalStretch;

TEST(DamageLawRegistry, EveryLawOnceInTheOrderOfTheList)
{
  const auto &laws = pdfrac::damage_laws();
  ASSERT_EQ(laws.size(), 6u);
  for (size_t k = 0; k < laws.size(); k++) EXPECT_EQ(laws[k].index, (int) k);
  EXPECT_EQ(&pdfrac::damage_law<CriticalStretch>(), &laws[0]);
  EXPECT_EQ(&pdfrac::damage_law<WeibullCriticalStretch>(), &laws[2]);
  EXPECT_EQ(&pdfrac::damage_law<pdfrac::PmbFrozenCriticalStretch>(), &laws[5]);
  // the damage keyword takes the named ones; compat pmb picks its variants itself
  const std::vector<std::string> names = {"critical", "raised", "weibull"};
  EXPECT_EQ(pdfrac::damage_law_names(), names);
  for (const auto &n : names) EXPECT_EQ(pdfrac::find_damage_law(n)->name, n);
  EXPECT_EQ(pdfrac::find_damage_law("pmb"), nullptr);
  EXPECT_EQ(pdfrac::find_damage_law("Weibull"), nullptr);
}

TEST(DamageLawRegistry, TheTableHoldsWhatEachLawDeclares)
{
  const DamageLaw &w = pdfrac::damage_law<WeibullCriticalStretch>();
  EXPECT_TRUE(w.labelled);
  ASSERT_EQ(w.nparams, 3);
  EXPECT_STREQ(w.params[0].label, "k");
  EXPECT_STREQ(w.params[1].label, "scale");
  EXPECT_STREQ(w.params[2].label, "seed");
  EXPECT_EQ(w.usage(), "k <k> scale <scale> seed <seed>");
  EXPECT_TRUE(w.breaks_before_force);
  EXPECT_EQ(w.node_sum(), DamageLaw::SUM_NONE);
  const DamageLaw &r = pdfrac::damage_law<DamageRaisedCriticalStretch>();
  EXPECT_FALSE(r.labelled);
  EXPECT_EQ(r.usage(), "beta phi_c");
  EXPECT_EQ(r.node_sum(), DamageLaw::SUM_ADD);
  const double off[2] = {0.0, 0.3}, on[2] = {0.5, 0.3};
  EXPECT_TRUE(r.plain(off));
  EXPECT_FALSE(r.plain(on));
  EXPECT_EQ(pdfrac::damage_law<PmbCriticalStretch>().node_sum(), DamageLaw::SUM_MAX);
  EXPECT_EQ(pdfrac::damage_law<PmbUniformCriticalStretch>().node_sum(), DamageLaw::SUM_MAX);
  EXPECT_EQ(pdfrac::damage_law<pdfrac::PmbFrozenCriticalStretch>().node_sum(), DamageLaw::SUM_NONE);
  EXPECT_FALSE(pdfrac::damage_law<PmbCriticalStretch>().breaks_before_force);
}

namespace {
struct RecordLaw {
  std::string name;
  bool before = false;
  template <class Law> void run()
  {
    name = Law::name() ? Law::name() : "(pmb)";
    before = Law::breaks_before_force;
  }
};
}    // namespace

TEST(DamageLawRegistry, DispatchRunsTheLawOfTheHandle)
{
  for (const auto &law : pdfrac::damage_laws()) {
    RecordLaw r;
    pdfrac::with_damage_law(law, r);
    EXPECT_EQ(r.name, law.name ? law.name : "(pmb)");
    EXPECT_EQ(r.before, law.breaks_before_force);
  }
}

TEST(DamageLawRegistry, ValueRangesAndTheirText)
{
  const DamageParam *r = DamageRaisedCriticalStretch::params();
  EXPECT_EQ(pdfrac::damage_value_expected(r[0]), ">= 0");
  EXPECT_EQ(pdfrac::damage_value_expected(r[1]), "in [0,1)");
  EXPECT_TRUE(pdfrac::damage_value_ok(r[1], 0.0));
  EXPECT_FALSE(pdfrac::damage_value_ok(r[1], 1.0));
  EXPECT_FALSE(pdfrac::damage_value_ok(r[0], -1e-300));
  const DamageParam *w = WeibullCriticalStretch::params();
  EXPECT_EQ(pdfrac::damage_value_expected(w[0]), "> 0");
  EXPECT_FALSE(pdfrac::damage_value_ok(w[0], 0.0));
  EXPECT_TRUE(pdfrac::damage_value_ok(w[1], 1e-6));
  EXPECT_EQ(pdfrac::damage_value_expected(w[2]), "an integer in [1,2147483647]");
  EXPECT_TRUE(pdfrac::damage_value_ok(w[2], 1.0));
  EXPECT_TRUE(pdfrac::damage_value_ok(w[2], 2147483647.0));
  EXPECT_FALSE(pdfrac::damage_value_ok(w[2], 0.0));
  EXPECT_FALSE(pdfrac::damage_value_ok(w[2], 2.5));
  EXPECT_FALSE(pdfrac::damage_value_ok(w[2], 2147483648.0));
}

// the node state a law's threshold reads, as the bond loop gives it
namespace {
struct FakeNodes {
  std::vector<double> phi;
  std::vector<std::uint64_t> ids;
  double damage(int n) const { return phi[n]; }
  std::uint64_t id(int n) const { return ids[n]; }
};
}    // namespace

TEST(DamageRaisedCriticalStretch, ThresholdFromTheNodesIsTheLargerDamages)
{
  FakeNodes nodes{{0.1, 0.5, 0.25}, {1, 2, 3}};
  const double v[2] = {2.0, 0.2}, s0 = 1.0e-3;
  EXPECT_EQ(DamageRaisedCriticalStretch::threshold(v, s0, nodes, 0, 1, 0),
            DamageRaisedCriticalStretch::threshold(s0, 0.5, 2.0, 0.2));
  EXPECT_EQ(DamageRaisedCriticalStretch::threshold(v, s0, nodes, 1, 0, 0),
            DamageRaisedCriticalStretch::threshold(s0, 0.5, 2.0, 0.2));
  EXPECT_EQ(DamageRaisedCriticalStretch::threshold(v, s0, nodes, 0, 0, 0), s0);    // 0.1 < 0.2
}

/* ----------------------------------------------------------------------
   the Weibull law: s0_bond = s0 lambda (-ln U)^(1/k), U from the bond's node IDs
------------------------------------------------------------------------- */

TEST(WeibullCriticalStretch, TheDrawIsTheBondsNotTheOrderOfItsNodes)
{
  for (std::uint64_t a = 1; a < 200; a += 7)
    for (std::uint64_t b = a + 1; b < 400; b += 13) {
      const double u = pdfrac::bond_uniform(42, a, b, 0);
      EXPECT_GT(u, 0.0);
      EXPECT_LT(u, 1.0);
      EXPECT_EQ(u, pdfrac::bond_uniform(42, b, a, 0));
      EXPECT_NE(u, pdfrac::bond_uniform(43, a, b, 0)) << "the seed enters";
      EXPECT_NE(u, pdfrac::bond_uniform(42, a, b, 1)) << "the kind enters";
    }
  // neither 0 nor 1 at the extremes of the 53 bits
  EXPECT_GT(pdfrac::bond_uniform(1, 1, 2, 0), 0.0);
  FakeNodes nodes{{0.0, 0.0}, {17, 4711}};
  const double v[3] = {6.0, 1.2, 99.0};
  const double t = WeibullCriticalStretch::threshold(v, 2.0e-3, nodes, 0, 1, 1);
  EXPECT_EQ(t, WeibullCriticalStretch::threshold(v, 2.0e-3, nodes, 1, 0, 1));
  EXPECT_EQ(t,
            2.0e-3 * 1.2 * std::pow(-std::log(pdfrac::bond_uniform(99, 17, 4711, 1)), 1.0 / 6.0));
}

namespace {
// the factors lambda (-ln U)^(1/k) of n bonds of a 3D-like family pattern of node IDs
std::vector<double> weibull_factors(double k, double scale, std::uint64_t seed, int n)
{
  std::vector<double> f;
  f.reserve(n);
  for (int b = 0; f.size() < (size_t) n; b++) {
    const std::uint64_t i = 1 + b / 40, j = i + 1 + (std::uint64_t)(b % 40) * 37;
    f.push_back(WeibullCriticalStretch::factor(k, scale, seed, i, j, b % 3 == 0 ? 1 : 0));
  }
  return f;
}
}    // namespace

// mean lambda G(1 + 1/k) and variance lambda^2 (G(1 + 2/k) - G(1 + 1/k)^2) of the Weibull
// distribution, and its quantiles: the sample must agree within 4.5 standard errors
TEST(WeibullCriticalStretch, FactorsFollowTheWeibullDistribution)
{
  const int n = 200000;
  for (const double k : {1.5, 6.0, 12.0}) {
    const double scale = 1.3;
    const auto f = weibull_factors(k, scale, 20261224, n);
    double mean = 0.0;
    for (double x : f) mean += x;
    mean /= n;
    double m2 = 0.0, m4 = 0.0;
    for (double x : f) {
      const double d = (x - mean) * (x - mean);
      m2 += d;
      m4 += d * d;
    }
    const double var = m2 / (n - 1);
    m4 /= n;
    const double g1 = std::tgamma(1.0 + 1.0 / k), g2 = std::tgamma(1.0 + 2.0 / k);
    const double mean_exact = scale * g1, var_exact = scale * scale * (g2 - g1 * g1);
    EXPECT_NEAR(mean, mean_exact, 4.5 * std::sqrt(var_exact / n)) << "k = " << k;
    EXPECT_NEAR(var, var_exact, 4.5 * std::sqrt((m4 - var * var) / n)) << "k = " << k;
    for (const double p : {0.01, 0.1, 0.5, 0.9, 0.99}) {
      const double q = scale * std::pow(-std::log(1.0 - p), 1.0 / k);
      const double below =
          (double) std::count_if(f.begin(), f.end(), [q](double x) { return x <= q; }) / n;
      EXPECT_NEAR(below, p, 4.5 * std::sqrt(p * (1.0 - p) / n)) << "k = " << k << " p = " << p;
    }
  }
}

// another seed draws other numbers, from the same distribution
TEST(WeibullCriticalStretch, SeedsDrawIndependentSamples)
{
  const int n = 50000;
  const auto a = weibull_factors(6.0, 1.0, 1, n), b = weibull_factors(6.0, 1.0, 2, n);
  double ma = 0.0, mb = 0.0;
  for (int q = 0; q < n; q++) {
    ma += a[q];
    mb += b[q];
  }
  ma /= n;
  mb /= n;
  double cov = 0.0, va = 0.0, vb = 0.0;
  for (int q = 0; q < n; q++) {
    cov += (a[q] - ma) * (b[q] - mb);
    va += (a[q] - ma) * (a[q] - ma);
    vb += (b[q] - mb) * (b[q] - mb);
  }
  EXPECT_LT(std::fabs(cov / std::sqrt(va * vb)), 4.5 / std::sqrt((double) n));
}
