/* damage laws: Silling's critical stretch and peri/pmb's per-node rule */

#include "core/damage_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <random>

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
