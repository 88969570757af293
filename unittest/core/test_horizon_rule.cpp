/* bonds across resolutions (core/horizon_rule.h): the patch test of each rule on a 2D
   graded node set (core/graded_lattice.h): an affine displacement of a strip whose left
   half has spacing 2h and right half h (m = 3 on both), periodic along y; bond-based
   forces of the constant micromodulus c(delta) = 9E / (pi t delta^3), HHB partial volumes.
   Bulk nodes feel no force under any rule; near the interface each rule leaves a ghost
   force, reported against the bulk bond forces; momentum is conserved to round-off. */

#include "core/graded_lattice.h"
#include "core/horizon_rule.h"
#include "core/partial_volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using pdfrac::HorizonRule;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kH = 1.0e-3;    // the fine spacing
constexpr int kM = 3;

struct PatchResult {
  double ghost;        // largest |f| near the interface / bulk bond forces of a node
  double bulk;         // largest |f| of the bulk nodes / the same
  double momentum;     // |sum V f| / sum |V f| over the bonds
  int nodes;
};

PatchResult patch_test(HorizonRule rule, const double grad[2][2])
{
  // x in [0, 64 h] (coarse 2h for x < 32 h), y in [0, 24 h], periodic along y
  pdfrac::GradedBox body;
  body.hi[0] = 64 * kH;
  body.hi[1] = 24 * kH;
  pdfrac::GradedZone fine;
  fine.level = 1;
  fine.box.lo[0] = 32 * kH;
  fine.box.hi[0] = 64 * kH;
  fine.box.hi[1] = 24 * kH;
  const pdfrac::GradedLattice lattice(2, body, 2 * kH, {fine});
  const std::vector<pdfrac::GradedNode> nodes = lattice.nodes();
  const int n = (int) nodes.size();
  const double ly = 24 * kH, E = 72.0e9;
  std::vector<double> f(2 * n, 0.0), bond_sum(n, 0.0);
  double momentum[2] = {0, 0}, magnitude = 0.0;
  auto cutoff = [](double h) { return h + 0.5 * h / kM; };
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double xi[2] = {nodes[j].x[0] - nodes[i].x[0], nodes[j].x[1] - nodes[i].x[1]};
      xi[1] -= ly * std::round(xi[1] / ly);
      const double r0 = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1]);
      pdfrac::HorizonBond bonds[2];
      const int nb = pdfrac::horizon_bonds(rule, kM * nodes[i].dx, kM * nodes[j].dx, r0, cutoff,
                                           bonds);
      const double y[2] = {xi[0] + grad[0][0] * xi[0] + grad[0][1] * xi[1],
                           xi[1] + grad[1][0] * xi[0] + grad[1][1] * xi[1]};
      const double r = std::sqrt(y[0] * y[0] + y[1] * y[1]);
      const double s = r / r0 - 1.0;
      const double dx_ij = 0.5 * (nodes[i].dx + nodes[j].dx);
      for (int b = 0; b < nb; b++) {
        const double h = bonds[b].horizon;
        const double c = 9.0 * E / (kPi * h * h * h);
        const double w = pdfrac::volume_fraction(pdfrac::VolumeRule::HHB, r0, h, dx_ij);
        const double a = bonds[b].share * c * w * s / r;    // per unit y, per partner volume
        for (int d = 0; d < 2; d++) {
          f[2 * i + d] += a * nodes[j].volume * y[d];
          f[2 * j + d] -= a * nodes[i].volume * y[d];
          momentum[d] += nodes[i].volume * a * nodes[j].volume * y[d] -
                         nodes[j].volume * a * nodes[i].volume * y[d];
        }
        bond_sum[i] += std::fabs(a) * nodes[j].volume * r;
        bond_sum[j] += std::fabs(a) * nodes[i].volume * r;
        magnitude += 2.0 * std::fabs(a) * nodes[i].volume * nodes[j].volume * r;
      }
    }
  // the bulk bond forces: a fine node far from the interface and the ends
  double reference = 0.0;
  for (int i = 0; i < n; i++)
    if (std::fabs(nodes[i].x[0] - 48 * kH) < kH) reference = std::fmax(reference, bond_sum[i]);
  PatchResult out{0.0, 0.0, 0.0, n};
  const double reach = 2.0 * kM * 2 * kH;    // two coarse horizons
  for (int i = 0; i < n; i++) {
    const double x = nodes[i].x[0];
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
  for (HorizonRule rule : {HorizonRule::Min, HorizonRule::Max, HorizonRule::Mean, HorizonRule::Dual}) {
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

// the patch test: uniaxial stretch, shear and a mixed gradient
TEST(HorizonRule, PatchTestAcrossARefinementInterface)
{
  const double gradients[3][2][2] = {{{1e-4, 0}, {0, 0}}, {{0, 1e-4}, {1e-4, 0}},
                                     {{1e-4, 3e-5}, {-2e-5, -5e-5}}};
  const char *names[3] = {"uniaxial", "shear", "mixed"};
  for (HorizonRule rule : {HorizonRule::Min, HorizonRule::Max, HorizonRule::Mean, HorizonRule::Dual})
    for (int g = 0; g < 3; g++) {
      const PatchResult r = patch_test(rule, gradients[g]);
      std::printf("[ measured ] patch test, rule %-4s, %-8s: ghost force %.3e, bulk %.1e of the "
                  "bulk bond forces; momentum %.1e (%d nodes)\n",
                  pdfrac::horizon_rule_name(rule), names[g], r.ghost, r.bulk, r.momentum,
                  r.nodes);
      EXPECT_LT(r.bulk, 1e-12) << "bulk nodes of an affine field feel no force";
      EXPECT_LT(r.momentum, 1e-14);
      EXPECT_GT(r.ghost, 0.0);
    }
}
