#include "core/lamina_fit.h"

#include <cmath>
#include <utility>

namespace pdfrac {

namespace {
  constexpr double kHalfPi = 1.57079632679489661923;
}

void rotated_lamina_moments(const LaminaConstants &lc, double c, double s, double q[kMoments])
{
  // the model's stiffness is fully symmetric (Q12 = Q66): C = sum over its material-axis
  // moments; rotating a fully symmetric tensor rotates each direction n into R n
  double t[kMoments], p[kMoments];
  direction_moments(c, s, t);     // fiber direction in grid axes
  direction_moments(-s, c, p);    // transverse direction
  // C_abcd = Q11 t^4 + Q22 p^4 + 6 Q12 sym(t t p p): in moments, n1^2 n2^2 of the
  // symmetrised t t p p is (t1^2 p2^2 + p1^2 t2^2 + 4 t1 t2 p1 p2) / 6, etc.
  const double q11 = lc.q11, q22 = lc.q22, q12 = lc.q12;
  const double t1 = c, t2 = s, p1 = -s, p2 = c;
  const double sym11 = t1 * t1 * p1 * p1;
  const double sym22 = t2 * t2 * p2 * p2;
  const double sym12 = (t1 * t1 * p2 * p2 + p1 * p1 * t2 * t2 + 4.0 * t1 * t2 * p1 * p2) / 6.0;
  const double sym16 = (t1 * t1 * p1 * p2 + p1 * p1 * t1 * t2) / 2.0;
  const double sym26 = (t2 * t2 * p1 * p2 + p2 * p2 * t1 * t2) / 2.0;
  q[0] = q11 * t[0] + q22 * p[0] + 6.0 * q12 * sym11;
  q[1] = q11 * t[1] + q22 * p[1] + 6.0 * q12 * sym22;
  q[2] = q11 * t[2] + q22 * p[2] + 6.0 * q12 * sym12;
  q[3] = q11 * t[3] + q22 * p[3] + 6.0 * q12 * sym16;
  q[4] = q11 * t[4] + q22 * p[4] + 6.0 * q12 * sym26;
}

double fiber_deviation(double dx, double dy, double c, double s)
{
  double along = dx * c + dy * s, across = -dx * s + dy * c;
  // the half plane along >= 0 first, so that both ends of a bond give the same bits
  if (along < 0.0 || (along == 0.0 && across < 0.0)) {
    along = -along;
    across = -across;
  }
  const double d = std::atan2(across, along);
  return d <= -kHalfPi ? d + 2.0 * kHalfPi : d;
}

double fiber_band(double above, double below, bool on_line)
{
  if (on_line) return 0.0;
  const bool has_above = above > 0.0, has_below = below > 0.0;
  if (has_above && has_below) return (above > below ? above : below) * (1.0 + 1.0e-9);
  if (has_above) return above * (1.0 + 1.0e-9);
  if (has_below) return below * (1.0 + 1.0e-9);
  return -1.0;    // no candidate: no fiber bond
}

void MomentFitSums::clear()
{
  for (double &v : moments) v = 0.0;
  for (double &v : jacobian) v = 0.0;
}

void MomentFitSums::add(double krv, const double a[kMoments], const double m[kMoments])
{
  const double f = matrix_factor(a, m);
  for (int k = 0; k < kMoments; k++) moments[k] += krv * f * m[k];
  if (!matrix_factor_active(a, m)) return;
  for (int k = 0; k < kMoments; k++)
    for (int l = 0; l < kMoments; l++) jacobian[k * kMoments + l] += krv * m[k] * m[l];
}

bool moment_fit_step(const MomentFitSums &sums, const double target[kMoments], double a[kMoments])
{
  // Gaussian elimination with partial pivoting on [J | target - moments]
  double m[kMoments][kMoments + 1];
  double scale = 0.0;
  for (int k = 0; k < kMoments; k++) {
    for (int l = 0; l < kMoments; l++) m[k][l] = sums.jacobian[k * kMoments + l];
    m[k][kMoments] = target[k] - sums.moments[k];
    scale = std::fmax(scale, std::fabs(m[k][k]));
  }
  if (!(scale > 0.0)) return false;
  for (int col = 0; col < kMoments; col++) {
    int pivot = col;
    for (int r = col + 1; r < kMoments; r++)
      if (std::fabs(m[r][col]) > std::fabs(m[pivot][col])) pivot = r;
    if (!(std::fabs(m[pivot][col]) > 1.0e-14 * scale)) return false;
    for (int l = 0; l <= kMoments; l++) std::swap(m[col][l], m[pivot][l]);
    for (int r = 0; r < kMoments; r++) {
      if (r == col) continue;
      const double q = m[r][col] / m[col][col];
      for (int l = col; l <= kMoments; l++) m[r][l] -= q * m[col][l];
    }
  }
  for (int k = 0; k < kMoments; k++) a[k] += m[k][kMoments] / m[k][k];
  return true;
}

double moment_fit_residual(const MomentFitSums &sums, const double target[kMoments])
{
  double largest = 0.0, worst = 0.0;
  for (int k = 0; k < kMoments; k++) {
    largest = std::fmax(largest, std::fabs(target[k]));
    worst = std::fmax(worst, std::fabs(target[k] - sums.moments[k]));
  }
  return largest > 0.0 ? worst / largest : worst;
}

}    // namespace pdfrac
