/* bonds across resolutions (core/horizon_rule.h): the patch test of each rule on a 2D
   graded node set (core/graded_lattice.h): an affine displacement of a strip whose left
   half has spacing 2h and right half h (m = 3 on both), periodic along y; bond-based
   forces of the constant micromodulus c(delta) = 9E / (pi t delta^3), HHB partial volumes.
   Bulk nodes feel no force under any rule; near the interface each rule leaves a ghost
   force of 6-21 % of the bulk bond forces, which the patch-test correction (bond factors
   that zero each node's third moment) takes below 3e-5, with factors 0.70-1.32 for the
   mean rule; momentum is conserved to round-off. */

#include "core/graded_lattice.h"
#include "core/horizon_rule.h"
#include "core/partial_volume.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

using pdfrac::HorizonRule;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kH = 1.0e-3;    // the fine spacing
constexpr int kM = 3;

struct PatchResult {
  double ghost;       // largest |f| near the interface / bulk bond forces of a node
  double bulk;        // largest |f| of the bulk nodes / the same
  double momentum;    // |sum V f| / sum |V f| over the bonds
  int nodes;
};

// x in [0, 64 h] (coarse 2h for x < 32 h), y in [0, 24 h], periodic along y
struct Strip {
  std::vector<pdfrac::GradedNode> nodes;
  std::vector<pdfrac::PatchBond> bonds;
  std::vector<double> r0, xi0, xi1;    // per bond: reference length and vector
};

constexpr double kLy = 24 * kH;

Strip make_strip(HorizonRule rule)
{
  pdfrac::GradedBox body;
  body.hi[0] = 64 * kH;
  body.hi[1] = kLy;
  pdfrac::GradedZone fine;
  fine.level = 1;
  fine.box.lo[0] = 32 * kH;
  fine.box.hi[0] = 64 * kH;
  fine.box.hi[1] = kLy;
  Strip s;
  s.nodes = pdfrac::GradedLattice(2, body, 2 * kH, {fine}).nodes();
  const int n = (int) s.nodes.size();
  const double E = 72.0e9;
  auto cutoff = [](double h) { return h + 0.5 * h / kM; };
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      const pdfrac::GradedNode &a = s.nodes[i], &b = s.nodes[j];
      double xi[2] = {b.x[0] - a.x[0], b.x[1] - a.x[1]};
      xi[1] -= kLy * std::round(xi[1] / kLy);
      const double r0 = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1]);
      pdfrac::HorizonBond hb[2];
      const int nb = pdfrac::horizon_bonds(rule, kM * a.dx, kM * b.dx, r0, cutoff, hb);
      for (int k = 0; k < nb; k++) {
        const double h = hb[k].horizon;
        const double cw =
            hb[k].share * 9.0 * E / (kPi * h * h * h) *
            pdfrac::volume_fraction(pdfrac::VolumeRule::HHB, r0, h, 0.5 * (a.dx + b.dx));
        s.bonds.push_back({i, j, {xi[0] / r0, xi[1] / r0}, cw * b.volume, cw * a.volume});
        s.r0.push_back(r0);
        s.xi0.push_back(xi[0]);
        s.xi1.push_back(xi[1]);
      }
    }
  return s;
}

// the forces of an affine displacement with bond factors beta (empty: 1)
PatchResult patch_test(const Strip &s, const double grad[2][2], const std::vector<double> &beta)
{
  const int n = (int) s.nodes.size();
  std::vector<double> f(2 * n, 0.0), bond_sum(n, 0.0);
  double momentum[2] = {0, 0}, magnitude = 0.0;
  for (size_t k = 0; k < s.bonds.size(); k++) {
    const pdfrac::PatchBond &b = s.bonds[k];
    const double xi[2] = {s.xi0[k], s.xi1[k]};
    const double y[2] = {xi[0] + grad[0][0] * xi[0] + grad[0][1] * xi[1],
                         xi[1] + grad[1][0] * xi[0] + grad[1][1] * xi[1]};
    const double r = std::sqrt(y[0] * y[0] + y[1] * y[1]);
    const double factor = (beta.empty() ? 1.0 : beta[k]) * (r / s.r0[k] - 1.0) / r;
    const double vi = s.nodes[b.i].volume, vj = s.nodes[b.j].volume;
    for (int d = 0; d < 2; d++) {
      f[2 * b.i + d] += factor * b.k_i * y[d];
      f[2 * b.j + d] -= factor * b.k_j * y[d];
      momentum[d] += vi * factor * b.k_i * y[d] - vj * factor * b.k_j * y[d];
    }
    bond_sum[b.i] += std::fabs(factor * b.k_i) * r;
    bond_sum[b.j] += std::fabs(factor * b.k_j) * r;
    magnitude += std::fabs(factor * b.k_i) * r * vi + std::fabs(factor * b.k_j) * r * vj;
  }
  // the bulk bond forces: a fine node far from the interface and the ends
  double reference = 0.0;
  for (int i = 0; i < n; i++)
    if (std::fabs(s.nodes[i].x[0] - 48 * kH) < kH) reference = std::fmax(reference, bond_sum[i]);
  PatchResult out{0.0, 0.0, 0.0, n};
  const double reach = 2.0 * kM * 2 * kH;    // two coarse horizons
  for (int i = 0; i < n; i++) {
    const double x = s.nodes[i].x[0];
    if (x < reach || x > 64 * kH - reach) continue;    // the free ends
    const double fi = std::hypot(f[2 * i], f[2 * i + 1]) / reference;
    if (std::fabs(x - 32 * kH) < reach)
      out.ghost = std::fmax(out.ghost, fi);
    else
      out.bulk = std::fmax(out.bulk, fi);
  }
  out.momentum = std::hypot(momentum[0], momentum[1]) / magnitude;
  return out;
}

// the correction, held at the nodes whose families the free ends do not cut
pdfrac::PatchCorrection correct(const Strip &s)
{
  const double reach = kM * 2 * kH * 1.2;
  std::vector<char> held(s.nodes.size(), 0);
  for (size_t i = 0; i < s.nodes.size(); i++)
    held[i] = s.nodes[i].x[0] > reach && s.nodes[i].x[0] < 64 * kH - reach;
  return pdfrac::patch_correction(2, (int) s.nodes.size(), s.bonds, held, 1e-10, 1000);
}

}    // namespace

TEST(HorizonRule, NamesParseBack)
{
  for (const auto &name : pdfrac::horizon_rule_names()) {
    HorizonRule rule;
    ASSERT_TRUE(pdfrac::parse_horizon_rule(name, rule)) << name;
    EXPECT_EQ(name, pdfrac::horizon_rule_name(rule));
  }
  HorizonRule rule;
  EXPECT_FALSE(pdfrac::parse_horizon_rule("median", rule));
}

TEST(HorizonRule, EqualHorizonsGiveOneFullBondUnderEveryRule)
{
  auto cutoff = [](double h) { return h; };
  for (HorizonRule rule :
       {HorizonRule::Min, HorizonRule::Max, HorizonRule::Mean, HorizonRule::Dual}) {
    pdfrac::HorizonBond bonds[2];
    const int n = pdfrac::horizon_bonds(rule, 3.0, 3.0, 2.0, cutoff, bonds);
    double share = 0.0;
    for (int b = 0; b < n; b++) {
      EXPECT_EQ(bonds[b].horizon, 3.0);
      share += bonds[b].share;
    }
    EXPECT_EQ(share, 1.0) << pdfrac::horizon_rule_name(rule);
    EXPECT_EQ(pdfrac::horizon_bonds(rule, 3.0, 3.0, 3.5, cutoff, bonds), 0);
  }
}

// the patch test: uniaxial stretch, shear and a mixed gradient, each rule without and
// with the patch-test correction of its bonds
TEST(HorizonRule, PatchTestAcrossARefinementInterface)
{
  const double gradients[3][2][2] = {
      {{1e-4, 0}, {0, 0}}, {{0, 1e-4}, {1e-4, 0}}, {{1e-4, 3e-5}, {-2e-5, -5e-5}}};
  const char *names[3] = {"uniaxial", "shear", "mixed"};
  for (HorizonRule rule :
       {HorizonRule::Min, HorizonRule::Max, HorizonRule::Mean, HorizonRule::Dual}) {
    const Strip strip = make_strip(rule);
    const pdfrac::PatchCorrection c = correct(strip);
    double lo = 1.0, hi = 1.0;
    for (double b : c.beta) {
      lo = std::fmin(lo, b);
      hi = std::fmax(hi, b);
    }
    std::printf("[ measured ] rule %-4s: correction in %d sweeps, third moments to %.1e, "
                "factors %.4f to %.4f\n",
                pdfrac::horizon_rule_name(rule), c.iterations, c.residual, lo, hi);
    EXPECT_LT(c.residual, 1e-9);
    EXPECT_GT(lo, 0.0) << "no bond may turn soft-negative";
    if (rule == HorizonRule::Mean) {
      // the rule that needs the least correction
      EXPECT_GT(lo, 0.6);
      EXPECT_LT(hi, 1.4);
    }
    for (int g = 0; g < 3; g++) {
      const PatchResult plain = patch_test(strip, gradients[g], {});
      const PatchResult fixed = patch_test(strip, gradients[g], c.beta);
      std::printf("[ measured ] patch test, rule %-4s, %-8s: ghost force %.3e, corrected %.3e "
                  "of the bulk bond forces (bulk %.1e, momentum %.1e, %d nodes)\n",
                  pdfrac::horizon_rule_name(rule), names[g], plain.ghost, fixed.ghost, fixed.bulk,
                  fixed.momentum, plain.nodes);
      EXPECT_LT(plain.bulk, 1e-12) << "bulk nodes of an affine field feel no force";
      EXPECT_LT(plain.momentum, 1e-14);
      EXPECT_LT(fixed.momentum, 1e-14);
      EXPECT_GT(plain.ghost, 1e-2) << "a change of resolution leaves ghost forces";
      EXPECT_LT(fixed.ghost, 1e-3) << "the correction removes them";
    }
  }
}

// the same in 3D: a block of 32 x 12 x 12 fine spacings, periodic along y and z, spacing
// 2h for x < 16 h and h beyond (m = 3), c(delta) = 12 E / (pi delta^4); the correction
// zeroes the ten components of each held node's third moment
TEST(HorizonRule, PatchTestAcrossARefinementInterfaceIn3D)
{
  pdfrac::GradedBox body;
  body.hi[0] = 32 * kH;
  body.hi[1] = body.hi[2] = 12 * kH;
  pdfrac::GradedZone fine;
  fine.level = 1;
  fine.box.lo[0] = 16 * kH;
  fine.box.hi[0] = 32 * kH;
  fine.box.hi[1] = fine.box.hi[2] = 12 * kH;
  const std::vector<pdfrac::GradedNode> nodes =
      pdfrac::GradedLattice(3, body, 2 * kH, {fine}).nodes();
  const int n = (int) nodes.size();
  const double period = 12 * kH, E = 72.0e9;
  auto cutoff = [](double h) { return h + 0.5 * h / kM; };
  std::vector<pdfrac::PatchBond> bonds;
  std::vector<std::array<double, 3>> xis;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double xi[3] = {nodes[j].x[0] - nodes[i].x[0], nodes[j].x[1] - nodes[i].x[1],
                      nodes[j].x[2] - nodes[i].x[2]};
      for (int d = 1; d < 3; d++) xi[d] -= period * std::round(xi[d] / period);
      const double r0 = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      pdfrac::HorizonBond hb[2];
      const int nb = pdfrac::horizon_bonds(HorizonRule::Mean, kM * nodes[i].dx, kM * nodes[j].dx,
                                           r0, cutoff, hb);
      for (int k = 0; k < nb; k++) {
        const double h = hb[k].horizon;
        const double cw = hb[k].share * 12.0 * E / (kPi * h * h * h * h) *
                          pdfrac::volume_fraction(pdfrac::VolumeRule::HHB, r0, h,
                                                  0.5 * (nodes[i].dx + nodes[j].dx));
        if (cw <= 0.0) continue;
        bonds.push_back({i,
                         j,
                         {xi[0] / r0, xi[1] / r0, xi[2] / r0},
                         cw * nodes[j].volume,
                         cw * nodes[i].volume});
        xis.push_back({{xi[0], xi[1], xi[2]}});
      }
    }
  const double reach = kM * 2 * kH * 1.2;
  std::vector<char> held(n, 0);
  for (int i = 0; i < n; i++) held[i] = nodes[i].x[0] > reach && nodes[i].x[0] < 32 * kH - reach;
  const pdfrac::PatchCorrection c = pdfrac::patch_correction(3, n, bonds, held, 1e-10, 2000);
  EXPECT_LT(c.residual, 1e-9);
  double lo = 1.0, hi = 1.0;
  for (double b : c.beta) {
    lo = std::fmin(lo, b);
    hi = std::fmax(hi, b);
  }
  EXPECT_GT(lo, 0.0);
  // a mixed gradient, forces with and without the factors
  const double grad[3][3] = {{1e-4, 3e-5, 0}, {-2e-5, -5e-5, 1e-5}, {0, 2e-5, 4e-5}};
  double ghost[2] = {0, 0}, reference = 0.0;
  for (int corrected = 0; corrected < 2; corrected++) {
    std::vector<double> f(3 * n, 0.0), bond_sum(n, 0.0);
    for (size_t k = 0; k < bonds.size(); k++) {
      const pdfrac::PatchBond &b = bonds[k];
      double y[3];
      for (int d = 0; d < 3; d++)
        y[d] = xis[k][d] + grad[d][0] * xis[k][0] + grad[d][1] * xis[k][1] + grad[d][2] * xis[k][2];
      const double r = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
      const double r0 =
          std::sqrt(xis[k][0] * xis[k][0] + xis[k][1] * xis[k][1] + xis[k][2] * xis[k][2]);
      const double factor = (corrected ? c.beta[k] : 1.0) * (r / r0 - 1.0) / r;
      for (int d = 0; d < 3; d++) {
        f[3 * b.i + d] += factor * b.k_i * y[d];
        f[3 * b.j + d] -= factor * b.k_j * y[d];
      }
      bond_sum[b.i] += std::fabs(factor * b.k_i) * r;
      bond_sum[b.j] += std::fabs(factor * b.k_j) * r;
    }
    if (!corrected)
      for (int i = 0; i < n; i++)
        if (std::fabs(nodes[i].x[0] - 24 * kH) < kH) reference = std::fmax(reference, bond_sum[i]);
    for (int i = 0; i < n; i++)
      if (std::fabs(nodes[i].x[0] - 16 * kH) < 4 * kH)
        ghost[corrected] = std::fmax(ghost[corrected],
                                     std::sqrt(f[3 * i] * f[3 * i] + f[3 * i + 1] * f[3 * i + 1] +
                                               f[3 * i + 2] * f[3 * i + 2]) /
                                         reference);
  }
  std::printf(
      "[ measured ] 3D patch test, rule mean, mixed: ghost force %.3e, corrected %.3e of the "
      "bulk bond forces; correction in %d iterations, factors %.4f to %.4f (%d nodes, %zu "
      "bonds)\n",
      ghost[0], ghost[1], c.iterations, lo, hi, n, bonds.size());
  EXPECT_GT(ghost[0], 1e-2);
  EXPECT_LT(ghost[1], 1e-3);
}
