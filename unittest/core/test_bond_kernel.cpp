/* the chunk kernels of the bond loop: stretch, force and the count of bonds past s0, against
   the formulas computed bond by bond, for every chunk length up to a full chunk */

#include "core/bond_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using pdfrac::BondChunk;

namespace {

struct Bond {
  double dx, dy, dz, r0, coef, s0;
};

// m bonds of random direction and stretch (-2 s0 ... 3 s0), written into the chunk as the
// bond loop's gather does (the tail of earlier, longer chunks left behind)
std::vector<Bond> fill(BondChunk &ch, int m, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0), stretch(-2.0, 3.0);
  std::vector<Bond> bonds(m);
  for (int q = 0; q < m; q++) {
    Bond &b = bonds[q];
    b.r0 = 1.0e-3 * (1.0 + 0.5 * (u(rng) + 1.0));
    b.s0 = 5.0e-4 * (1.0 + 0.1 * u(rng));
    double e[3] = {u(rng), u(rng), u(rng)};
    const double n = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    const double r = b.r0 * (1.0 + stretch(rng) * 5.0e-4);
    b.dx = r * e[0] / n;
    b.dy = r * e[1] / n;
    b.dz = r * e[2] / n;
    b.coef = 1.0e20 * (1.0 + 0.2 * u(rng));
    ch.dx[q] = b.dx;
    ch.dy[q] = b.dy;
    ch.dz[q] = b.dz;
    ch.inv_r0[q] = 1.0 / b.r0;
    ch.coef[q] = b.coef;
    ch.s0[q] = b.s0;
  }
  return bonds;
}

double stretch_of(const Bond &b)
{
  return std::sqrt(b.dx * b.dx + b.dy * b.dy + b.dz * b.dz) / b.r0 - 1.0;
}

// carries[q]: whether bond q carries force this step
void expect_forces(const BondChunk &ch, const std::vector<Bond> &bonds,
                   const std::vector<bool> &carries)
{
  for (int q = 0; q < (int) bonds.size(); q++) {
    const Bond &b = bonds[q];
    const double r = std::sqrt(b.dx * b.dx + b.dy * b.dy + b.dz * b.dz);
    const double s = stretch_of(b);
    const double fb = carries[q] ? b.coef * s / r : 0.0;
    EXPECT_NEAR(ch.stretch[q], s, 1e-15);
    // (the stretch is a difference of numbers near 1: a few 1e-16 absolute)
    const double tolerance = 4e-15 * b.coef;
    EXPECT_NEAR(ch.fx[q], b.dx * fb, tolerance);
    EXPECT_NEAR(ch.fy[q], b.dy * fb, tolerance);
    EXPECT_NEAR(ch.fz[q], b.dz * fb, tolerance);
  }
}

}    // namespace

// peri/pmb's order: every bond carries this step's force; the count (bonds with s > s0, one
// threshold) tells the loop whether any bond may break, and the padding never adds to it
TEST(BondKernel, PmbStretchForcesAndCountForEveryChunkLength)
{
  std::mt19937 rng(7);
  BondChunk ch;
  ch.clear();
  const double s0 = 5.0e-4;
  // long chunks first, then short ones: the tails hold stretched bonds of earlier chunks
  for (int k = 0; k < 2 * BondChunk::kSize; k++) {
    const int m = k < BondChunk::kSize ? BondChunk::kSize - k : k - BondChunk::kSize + 1;
    const std::vector<Bond> bonds = fill(ch, m, rng);
    const int n = ch.padded(m);
    ASSERT_EQ(n % BondChunk::kLanes, 0);
    ASSERT_GE(n, m);
    ASSERT_LT(n - m, BondChunk::kLanes);
    int over = 0;
    for (const Bond &b : bonds) over += stretch_of(b) > s0 ? 1 : 0;
    EXPECT_EQ(pdfrac::chunk_pmb_stretch(n, ch, s0), over) << m << " bonds";
    expect_forces(ch, bonds, std::vector<bool>(m, true));
  }
}

// the stretch of a bond at its reference length is 0 exactly (peri/pmb's NEAR_ZERO), so a
// node at rest has no force
TEST(BondKernel, PmbStretchAtTheReferenceLengthIsZero)
{
  BondChunk ch;
  ch.clear();
  const double r0 = 1.0e-3 / 3.0;
  ch.dx[0] = r0 * 0.6;
  ch.dy[0] = r0 * 0.8;
  ch.dz[0] = 0.0;
  ch.inv_r0[0] = 1.0 / r0;
  ch.coef[0] = 1.0e20;
  const int n = ch.padded(1);
  EXPECT_EQ(pdfrac::chunk_pmb_stretch(n, ch, 0.0), 0);
  EXPECT_EQ(ch.stretch[0], 0.0);
  EXPECT_EQ(ch.fx[0], 0.0);
  EXPECT_EQ(ch.fy[0], 0.0);
}

// Silling's law: a bond past its own s0 breaks before it carries force
TEST(BondKernel, CriticalStretchBreaksBeforeTheForce)
{
  std::mt19937 rng(11);
  BondChunk ch;
  ch.clear();
  for (int k = 0; k < 2 * BondChunk::kSize; k++) {
    const int m = k < BondChunk::kSize ? BondChunk::kSize - k : k - BondChunk::kSize + 1;
    const std::vector<Bond> bonds = fill(ch, m, rng);
    const int n = ch.padded(m);
    int over = 0;
    for (const Bond &b : bonds) over += stretch_of(b) > b.s0 ? 1 : 0;
    EXPECT_EQ(pdfrac::chunk_critical_stretch(n, ch), over) << m << " bonds";
    std::vector<bool> holds(m);
    for (int q = 0; q < m; q++) holds[q] = stretch_of(bonds[q]) <= bonds[q].s0;
    expect_forces(ch, bonds, holds);
  }
}
