/* the two loops of the linear peridynamic solid (core/lps_loop.h) on a small irregular
   cluster: forces are minus the gradient of the energy the loops tally (finite
   differences), Newton's third law, bonds split into two row shares give the sums of one,
   and the two breaking orders (before the force, after it with peri/lps's node rule) */

#include "core/lps.h"
#include "core/lps_loop.h"
#include "core/material.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

using pdfrac::LpsBondCoef;
using pdfrac::LpsBreakOrder;
using pdfrac::LpsPeriTracking;

namespace {

// a 4 x 4 x 4 cluster of unit spacing with jittered positions, horizon 1.8, each bond stored
// once on its lower node; the constants of each bond made per bond
struct Cluster {
  int n = 0;
  std::vector<double> x, x0, vfrac;
  std::vector<std::vector<int>> partner;
  std::vector<std::vector<LpsBondCoef>> coef;
  std::vector<int> nbond;
  std::vector<const int *> rows;
  pdfrac::LpsModuli moduli = pdfrac::lps_moduli(pdfrac::Model::ThreeD, 72.0e9, 0.22);
  std::vector<double> m;
};

struct PerBond {
  const Cluster *c;
  const LpsBondCoef &get(int i, int b) const { return c->coef[i][b]; }
};

Cluster make_cluster(double s0)
{
  Cluster c;
  std::mt19937 rng(4711);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1), volume(0.8, 1.2);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 4; k++) {
        for (double d : {i + jitter(rng), j + jitter(rng), k + jitter(rng)}) c.x0.push_back(d);
        c.vfrac.push_back(volume(rng));
      }
  c.n = (int) c.vfrac.size();
  c.partner.resize(c.n);
  c.coef.resize(c.n);
  const double delta = 1.8;
  const double A = pdfrac::lps_dilatation_coefficient(c.moduli);
  const double B = pdfrac::lps_deviatoric_coefficient(c.moduli);
  for (int i = 0; i < c.n; i++)
    for (int j = i + 1; j < c.n; j++) {
      const double dx = c.x0[3 * j] - c.x0[3 * i], dy = c.x0[3 * j + 1] - c.x0[3 * i + 1],
                   dz = c.x0[3 * j + 2] - c.x0[3 * i + 2];
      const double r0 = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (r0 > delta) continue;
      const double omega = 1.0 / r0, w = 1.0;
      LpsBondCoef b{r0, w,   omega * r0 * w, omega * w, A * r0, A * r0, B, B, s0 * r0,
                    s0, 0.0, r0 / 3.0,       false};
      c.partner[i].push_back(j);
      c.coef[i].push_back(b);
    }
  c.m.assign(c.n, 0.0);
  for (int i = 0; i < c.n; i++)
    for (size_t b = 0; b < c.partner[i].size(); b++) {
      const int j = c.partner[i][b];
      const double r0 = c.coef[i][b].r0;
      c.m[i] += pdfrac::lps_weighted_volume_term(1.0 / r0, r0, c.vfrac[j]);
      c.m[j] += pdfrac::lps_weighted_volume_term(1.0 / r0, r0, c.vfrac[i]);
    }
  for (int i = 0; i < c.n; i++) {
    c.nbond.push_back((int) c.partner[i].size());
    c.rows.push_back(c.partner[i].data());
  }
  c.x = c.x0;
  return c;
}

struct Step {
  std::vector<double> f, w, theta, u, v, length;
  std::vector<std::pair<int, int>> broken;
  double energy = 0.0;    // sum_i V_i W_i
};

// both loops over rows [0, split) and [split, n) as two shares
Step step(const Cluster &c, int split, LpsBreakOrder order, const pdfrac::LpsPeriBreaking *peri,
          LpsPeriTracking tracking)
{
  Step s;
  size_t nstored = 0;
  for (int i = 0; i < c.n; i++) nstored += c.nbond[i];
  s.length.assign(nstored, 0.0);
  s.theta.assign(c.n, 0.0);
  const pdfrac::LpsLoopInput<int> in{c.x.data(), c.vfrac.data(), c.nbond.data(), c.rows.data()};
  const PerBond geometry{&c};
  size_t k0 = 0;
  for (int i = 0; i < split; i++) k0 += c.nbond[i];
  for (const auto &share : {std::make_pair(0, split), std::make_pair(split, c.n)}) {
    const size_t first = share.first == 0 ? 0 : k0;
    if (order == LpsBreakOrder::BeforeForce)
      pdfrac::lps_dilatation_loop<LpsBreakOrder::BeforeForce>(in, geometry, share.first,
                                                              share.second, first, s.length.data(),
                                                              s.theta.data(), s.broken);
    else
      pdfrac::lps_dilatation_loop<LpsBreakOrder::AfterForce>(in, geometry, share.first,
                                                             share.second, first, s.length.data(),
                                                             s.theta.data(), s.broken);
  }
  s.u.resize(c.n);
  s.v.resize(c.n);
  for (int i = 0; i < c.n; i++) {
    s.theta[i] = pdfrac::lps_dilatation_from_sum(c.moduli, c.m[i], s.theta[i]);
    s.v[i] = 1.0 / c.m[i];
    s.u[i] = s.theta[i] * s.v[i];
  }
  s.f.assign(3 * c.n, 0.0);
  s.w.assign(c.n, 0.0);
  for (int i = 0; i < c.n; i++) s.w[i] = pdfrac::lps_dilatation_energy(c.moduli, s.theta[i]);
  pdfrac::LpsLoopOutput out;
  out.f = s.f.data();
  out.eatom = s.w.data();
  out.eflag_atom = true;
  out.broken = &s.broken;
  const pdfrac::LpsNodeState node{s.u.data(), s.v.data(), s.theta.data()};
  for (const auto &share : {std::make_pair(0, split), std::make_pair(split, c.n)}) {
    const size_t first = share.first == 0 ? 0 : k0;
    if (order == LpsBreakOrder::BeforeForce)
      pdfrac::lps_force_loop<LpsBreakOrder::BeforeForce, 1>(
          in, geometry, share.first, share.second, first, s.length.data(), node, nullptr, out);
    else if (tracking == LpsPeriTracking::Full)
      pdfrac::lps_force_loop<LpsBreakOrder::AfterForce, 1, LpsPeriTracking::Full>(
          in, geometry, share.first, share.second, first, s.length.data(), node, peri, out);
    else
      pdfrac::lps_force_loop<LpsBreakOrder::AfterForce, 1, LpsPeriTracking::Uniform>(
          in, geometry, share.first, share.second, first, s.length.data(), node, peri, out);
  }
  for (int i = 0; i < c.n; i++) s.energy += c.vfrac[i] * s.w[i];
  return s;
}

void deform(Cluster &c, double amplitude)
{
  for (int i = 0; i < c.n; i++) {
    const double *p = &c.x0[3 * i];
    c.x[3 * i] = p[0] + amplitude * (std::sin(p[1]) + 0.3 * p[0]);
    c.x[3 * i + 1] = p[1] + amplitude * std::cos(p[2] + p[0]);
    c.x[3 * i + 2] = p[2] + amplitude * 0.5 * p[1] * p[2];
  }
}

}    // namespace

TEST(LpsLoop, ForcesAreMinusTheGradientOfTheEnergy)
{
  Cluster c = make_cluster(1.0);
  deform(c, 1.0e-3);
  const Step s = step(c, c.n / 2, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None);
  EXPECT_TRUE(s.broken.empty());
  const double h = 1.0e-7;
  double largest = 0.0, worst = 0.0;
  for (int i = 0; i < c.n; i += 7)
    for (int d = 0; d < 3; d++) {
      Cluster plus = c, minus = c;
      plus.x[3 * i + d] += h;
      minus.x[3 * i + d] -= h;
      const double ep =
          step(plus, c.n / 2, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None).energy;
      const double em =
          step(minus, c.n / 2, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None).energy;
      const double numeric = -(ep - em) / (2.0 * h);
      const double analytic = c.vfrac[i] * s.f[3 * i + d];    // node force V_i f_i
      largest = std::fmax(largest, std::fabs(analytic));
      worst = std::fmax(worst, std::fabs(numeric - analytic));
    }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 1e-6 * largest);
}

TEST(LpsLoop, NodeForcesSumToZeroAndSharesGiveTheSameSums)
{
  Cluster c = make_cluster(1.0);
  deform(c, 2.0e-3);
  const Step one = step(c, c.n, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None);
  const Step two = step(c, 17, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None);
  double sum[3] = {0, 0, 0}, largest = 0.0;
  for (int i = 0; i < c.n; i++)
    for (int d = 0; d < 3; d++) {
      sum[d] += c.vfrac[i] * one.f[3 * i + d];
      largest = std::fmax(largest, std::fabs(c.vfrac[i] * one.f[3 * i + d]));
      EXPECT_NEAR(two.f[3 * i + d], one.f[3 * i + d], 1e-12 * std::fabs(one.f[3 * i + d]) + 1e-300);
    }
  for (int d = 0; d < 3; d++) EXPECT_LT(std::fabs(sum[d]), 1e-12 * largest * c.n);
  EXPECT_NEAR(two.energy, one.energy, 1e-14 * one.energy);
}

// s0 just below the largest stretch: Silling's order removes those bonds from theta and
// forces; peri/lps's order gives them their force in this step and lists them after
TEST(LpsLoop, BreakingOrders)
{
  Cluster probe = make_cluster(1.0);
  deform(probe, 2.0e-3);
  double smax = 0.0;
  for (int i = 0; i < probe.n; i++)
    for (int b = 0; b < probe.nbond[i]; b++) {
      const int j = probe.partner[i][b];
      const double dx = probe.x[3 * j] - probe.x[3 * i],
                   dy = probe.x[3 * j + 1] - probe.x[3 * i + 1],
                   dz = probe.x[3 * j + 2] - probe.x[3 * i + 2];
      smax = std::fmax(smax, std::sqrt(dx * dx + dy * dy + dz * dz) / probe.coef[i][b].r0 - 1.0);
    }
  Cluster c = make_cluster(0.9 * smax);
  deform(c, 2.0e-3);
  const Step before = step(c, c.n, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None);
  const Step after = step(c, c.n, LpsBreakOrder::AfterForce, nullptr, LpsPeriTracking::Uniform);
  ASSERT_FALSE(before.broken.empty());
  EXPECT_EQ(before.broken, after.broken);
  Cluster intact = make_cluster(1.0);
  deform(intact, 2.0e-3);
  const Step all =
      step(intact, intact.n, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None);
  // peri/lps's order: this step's forces are those of the intact family
  for (int k = 0; k < 3 * c.n; k++)
    EXPECT_NEAR(after.f[k], all.f[k], 1e-12 * std::fabs(all.f[k]) + 1e-300);
  double changed = 0.0;
  for (int k = 0; k < 3 * c.n; k++) changed = std::fmax(changed, std::fabs(before.f[k] - all.f[k]));
  EXPECT_GT(changed, 0.0);
  // the node rule with alpha = 0: the next s0 of every node with a bond is s00, the
  // smallest stretch its bonds' smallest
  std::vector<double> neg_s0(c.n, DBL_MAX), smin(c.n, DBL_MAX), s0node(c.n, DBL_MAX);
  const pdfrac::LpsPeriBreaking peri{false, s0node.data(), nullptr, neg_s0.data(), smin.data()};
  const Step tracked = step(c, c.n, LpsBreakOrder::AfterForce, &peri, LpsPeriTracking::Full);
  EXPECT_TRUE(tracked.broken.empty()) << "s0 of the last step is unset: nothing breaks";
  for (int i = 0; i < c.n; i++) {
    EXPECT_EQ(-neg_s0[i], c.coef[0][0].s00);
    EXPECT_LT(smin[i], smax);
  }
}

// the loop's fused arithmetic is the force state of core/lps.h: the same node forces as
// sum over the bonds of lps_bond_force(...) V w along the deformed bond
TEST(LpsLoop, ForcesAreTheCoreForceState)
{
  Cluster c = make_cluster(1.0);
  deform(c, 2.0e-3);
  const Step s = step(c, c.n, LpsBreakOrder::BeforeForce, nullptr, LpsPeriTracking::None);
  std::vector<double> f(3 * c.n, 0.0);
  for (int i = 0; i < c.n; i++)
    for (int b = 0; b < c.nbond[i]; b++) {
      const int j = c.partner[i][b];
      const LpsBondCoef &k = c.coef[i][b];
      double y[3], r = 0.0;
      for (int d = 0; d < 3; d++) {
        y[d] = c.x[3 * j + d] - c.x[3 * i + d];
        r += y[d] * y[d];
      }
      r = std::sqrt(r);
      const double t = pdfrac::lps_bond_force(c.moduli, s.theta[i], s.theta[j], c.m[i], c.m[j],
                                              1.0 / k.r0, k.r0, r - k.r0);
      for (int d = 0; d < 3; d++) {
        f[3 * i + d] += t * k.weight * c.vfrac[j] * y[d] / r;
        f[3 * j + d] -= t * k.weight * c.vfrac[i] * y[d] / r;
      }
    }
  double largest = 0.0, worst = 0.0;
  for (int k = 0; k < 3 * c.n; k++) {
    largest = std::fmax(largest, std::fabs(f[k]));
    worst = std::fmax(worst, std::fabs(f[k] - s.f[k]));
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 1e-12 * largest);
}
