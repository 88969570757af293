/* the sharp stable time step (core/spectral_bound.h): the largest eigenvalue of a
   tridiagonal matrix by Sturm bisection, and Lanczos iterations on spring chains whose
   spectra are known in closed form, with a dense top (the hard case: many eigenvalues
   just below the largest) and with unequal masses, split over "ranks" as the pair does. */

#include "core/spectral_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// a chain of n masses m between two walls, springs k: M^-1/2 K M^-1/2 y
void chain_apply(int n, double k, const std::vector<double> &m, const double *y, double *ay)
{
  for (int i = 0; i < n; i++) {
    const double ui = y[i] / std::sqrt(m[i]);
    const double ul = i > 0 ? y[i - 1] / std::sqrt(m[i - 1]) : 0.0;
    const double ur = i + 1 < n ? y[i + 1] / std::sqrt(m[i + 1]) : 0.0;
    ay[i] = k * (2.0 * ui - ul - ur) / std::sqrt(m[i]);
  }
}

}    // namespace

TEST(SpectralBound, TridiagonalLargestEigenvalueIsTheLaplaciansOwn)
{
  // tridiag(-1, 2, -1) of order n: 2 + 2 cos(pi / (n + 1))
  for (int n : {1, 2, 7, 50, 400}) {
    std::vector<double> a(n, 2.0), b(n > 0 ? n - 1 : 0, -1.0);
    const double exact = n == 1 ? 2.0 : 2.0 + 2.0 * std::cos(kPi / (n + 1));
    EXPECT_NEAR(pdfrac::tridiagonal_largest_eigenvalue(a, b), exact, 1.0e-13 * exact) << n;
  }
  // a diagonal matrix: its largest entry, wherever it sits
  EXPECT_DOUBLE_EQ(pdfrac::tridiagonal_largest_eigenvalue({1.0, 5.0, -3.0}, {0.0, 0.0}), 5.0);
}

TEST(SpectralBound, LanczosFindsTheTopOfADenseChainSpectrumFromBelow)
{
  // 20,000 equal masses: the top eigenvalues are 4 k/m (1 - O(j^2/n^2)), densely packed
  const int n = 20000;
  const double k = 3.0e7, mass = 2.5e-3;
  const std::vector<double> m(n, mass);
  const double exact = k / mass * (2.0 + 2.0 * std::cos(kPi / (n + 1)));
  pdfrac::SpectralOperator op;
  op.apply = [&](const double *y, double *ay) { chain_apply(n, k, m, y, ay); };
  op.sum_all = [](double v) { return v; };
  std::vector<double> start(n);
  for (int i = 0; i < n; i++) start[i] = pdfrac::start_entry((std::uint64_t) i + 1, 0);
  const pdfrac::LanczosResult r = pdfrac::largest_eigenvalue(op, start);
  std::printf("[ report ] chain of %d: Lanczos %d iterations, lambda/exact - 1 = %.3g, "
              "last change %.3g\n",
              n, r.iterations, r.lambda_max / exact - 1.0, r.last_change);
  EXPECT_TRUE(r.converged);
  // a Ritz value never exceeds the largest eigenvalue
  EXPECT_LE(r.lambda_max, exact * (1.0 + 1.0e-12));
  // and the time step it gives is within 0.1 % of the exact critical step (from above)
  const double dt = pdfrac::critical_timestep(r.lambda_max);
  const double dt_exact = pdfrac::critical_timestep(exact);
  EXPECT_GE(dt, dt_exact * (1.0 - 1.0e-12));
  EXPECT_LT(dt / dt_exact - 1.0, 1.0e-3);
  // with nearest neighbours only, every bond is at its worst phase in the top mode: the
  // Silling-Askari bound sqrt(2 m / sum k) is the sharp one
  EXPECT_NEAR(dt_exact / std::sqrt(2.0 * mass / (2.0 * k)), 1.0, 1.0e-6);
}

TEST(SpectralBound, LanczosWeighsEachNodeByItsOwnMass)
{
  // masses alternating 1 and 4 (a diatomic chain): the top of its optical band is
  // 2 k (1/m1 + 1/m2) = 2.5 k; with equal masses of their mean it would be 4 k / 2.5 = 1.6 k
  const int n = 4000;
  const double k = 1.0;
  std::vector<double> m(n);
  for (int i = 0; i < n; i++) m[i] = i % 2 ? 4.0 : 1.0;
  std::vector<double> start(n);
  for (int i = 0; i < n; i++) start[i] = pdfrac::start_entry((std::uint64_t) i + 1, 1);
  pdfrac::SpectralOperator op;
  op.apply = [&](const double *y, double *ay) { chain_apply(n, k, m, y, ay); };
  op.sum_all = [](double v) { return v; };
  const pdfrac::LanczosResult r = pdfrac::largest_eigenvalue(op, start);
  const double top = 2.0 * k * (1.0 / 1.0 + 1.0 / 4.0);
  std::printf("[ report ] diatomic chain: %d iterations, lambda/top - 1 = %.3g\n", r.iterations,
              r.lambda_max / top - 1.0);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.lambda_max, top * (1.0 + 1.0e-12));
  EXPECT_GT(r.lambda_max, top * (1.0 - 1.0e-3));
}

TEST(SpectralBound, StartEntriesAreSpreadAndTheSameForAnyRankCount)
{
  double sum = 0.0, lo = 1.0, hi = -1.0;
  const int n = 100000;
  for (int i = 1; i <= n; i++) {
    const double v = pdfrac::start_entry((std::uint64_t) i, i % 3);
    EXPECT_EQ(v, pdfrac::start_entry((std::uint64_t) i, i % 3));
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LT(std::fabs(sum / n), 0.01);
  EXPECT_LT(lo, -0.99);
  EXPECT_GT(hi, 0.99);
  EXPECT_GE(lo, -1.0);
  EXPECT_LE(hi, 1.0);
  // components of one node differ
  EXPECT_NE(pdfrac::start_entry(7, 0), pdfrac::start_entry(7, 1));
}
