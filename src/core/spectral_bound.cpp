/* PDFRAC: Lanczos iterations for the sharp stable time step (core/spectral_bound.h) */

#include "core/spectral_bound.h"

#include <algorithm>
#include <cmath>

namespace pdfrac {

namespace {

  // eigenvalues of the tridiagonal matrix below x (Sturm sequence of the LDL^T pivots)
  int count_below(const std::vector<double> &a, const std::vector<double> &b, double x)
  {
    int count = 0;
    double d = 1.0;
    for (size_t k = 0; k < a.size(); k++) {
      const double b2 = k > 0 ? b[k - 1] * b[k - 1] : 0.0;
      d = a[k] - x - (k > 0 ? b2 / d : 0.0);
      // a zero pivot: perturbed by round-off, the count stays right
      if (d == 0.0) d = -1.0e-300;
      if (d < 0.0) count++;
    }
    return count;
  }

  double dot(const std::vector<double> &u, const std::vector<double> &v)
  {
    double s = 0.0;
    for (size_t k = 0; k < u.size(); k++) s += u[k] * v[k];
    return s;
  }

}    // namespace

double tridiagonal_largest_eigenvalue(const std::vector<double> &a, const std::vector<double> &b)
{
  if (a.empty()) return 0.0;
  // Gershgorin's interval holds every eigenvalue
  double lo = a[0], hi = a[0];
  for (size_t k = 0; k < a.size(); k++) {
    const double r =
        (k > 0 ? std::fabs(b[k - 1]) : 0.0) + (k + 1 < a.size() ? std::fabs(b[k]) : 0.0);
    lo = std::min(lo, a[k] - r);
    hi = std::max(hi, a[k] + r);
  }
  const int n = (int) a.size();
  for (int it = 0; it < 200 && hi - lo > 1.0e-15 * std::max(std::fabs(lo), std::fabs(hi)); it++) {
    const double mid = 0.5 * (lo + hi);
    if (count_below(a, b, mid) == n)
      hi = mid;    // all below: the largest is below mid
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}

LanczosResult largest_eigenvalue(const SpectralOperator &op, std::vector<double> start,
                                 const LanczosSettings &settings)
{
  LanczosResult out;
  const size_t n = start.size();
  const double norm0 = std::sqrt(op.sum_all(dot(start, start)));
  if (!(norm0 > 0.0)) return out;
  std::vector<double> q(start), q_prev(n, 0.0), w(n);
  for (auto &v : q) v /= norm0;
  std::vector<double> alpha, beta, ritz;
  double beta_prev = 0.0;
  for (int k = 0; k < settings.max_iterations; k++) {
    // (also on a rank without entries: the operator's communication is collective)
    op.apply(q.data(), w.data());
    const double a = op.sum_all(dot(q, w));
    for (size_t e = 0; e < n; e++) w[e] -= a * q[e] + beta_prev * q_prev[e];
    // one more projection on q: without it round-off lets w drift back toward q
    const double c = op.sum_all(dot(q, w));
    for (size_t e = 0; e < n; e++) w[e] -= c * q[e];
    alpha.push_back(a + c);
    const double theta = tridiagonal_largest_eigenvalue(alpha, beta);
    ritz.push_back(theta);
    out.lambda_max = theta;
    out.iterations = k + 1;
    const double b = std::sqrt(op.sum_all(dot(w, w)));
    // an invariant subspace: theta is an eigenvalue, and the start vector saw no larger one
    if (!(b > 1.0e-13 * std::max(theta, 1.0e-300))) {
      out.converged = true;
      out.last_change = 0.0;
      return out;
    }
    if (k >= settings.window) {
      const double before = ritz[k - settings.window];
      out.last_change = theta > 0.0 ? (theta - before) / theta : 0.0;
      if (k + 1 >= settings.min_iterations && out.last_change < settings.tolerance) {
        out.converged = true;
        return out;
      }
    }
    beta.push_back(b);
    for (size_t e = 0; e < n; e++) {
      q_prev[e] = q[e];
      q[e] = w[e] / b;
    }
    beta_prev = b;
  }
  return out;
}

double start_entry(std::uint64_t id, int component)
{
  // splitmix64 of the pair
  std::uint64_t z = id * 4 + (std::uint64_t) component + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return 2.0 * ((double) (z >> 11) / 9007199254740992.0) - 1.0;
}

double critical_timestep(double lambda_max)
{
  return lambda_max > 0.0 ? 2.0 / std::sqrt(lambda_max) : 0.0;
}

}    // namespace pdfrac
