/* PDFRAC: chunk kernels of the bond loop (see bond_kernel.h) */

#include "core/bond_kernel.h"
#include "core/damage_law.h"
#include "core/vector_clones.h"

#include <cmath>

namespace pdfrac {

void BondChunk::clear()
{
  for (int q = 0; q < kPad; q++) {
    dx[q] = 1.0;
    dy[q] = dz[q] = 0.0;
    inv_r0[q] = 1.0;
    coef[q] = 0.0;
    s0[q] = kNever;
    fx[q] = fy[q] = fz[q] = stretch[q] = 0.0;
    s00[q] = alpha[q] = 0.0;
  }
}

namespace {
  constexpr double kPmbNearZero = 2.2204e-016;

  // Selects are written as products with 0/1 factors: GCC does not if-convert a select with
  // a division in one arm ("could trap"), so r > 0 ? 1/r : 0 would stay scalar.
  // z = 1 for coincident nodes (no force), 1/(r + z) is finite.
  PDFRAC_VECTOR_CLONES int critical_kernel(int n, BondChunk *__restrict c)
  {
    const double *dx = c->dx, *dy = c->dy, *dz = c->dz, *inv_r0 = c->inv_r0, *coef = c->coef,
                 *s0 = c->s0;
    double *fx = c->fx, *fy = c->fy, *fz = c->fz, *stretch = c->stretch;
    long nbreak = 0;
    for (int q = 0; q < n; q++) {
      const double r = std::sqrt(dx[q] * dx[q] + dy[q] * dy[q] + dz[q] * dz[q]);
      const double s = r * inv_r0[q] - 1.0;
      const double z = r > 0.0 ? 0.0 : 1.0;
      const double inv_r = 1.0 / (r + z);
      const double broken = CriticalStretch::breaks(s, s0[q]) ? 1.0 : 0.0;
      nbreak += (long) broken;
      const double fb = coef[q] * s * inv_r * ((1.0 - z) * (1.0 - broken));
      fx[q] = dx[q] * fb;
      fy[q] = dy[q] * fb;
      fz[q] = dz[q] * fb;
      stretch[q] = s;
    }
    return (int) nbreak;
  }

  PDFRAC_VECTOR_CLONES int pmb_kernel(int n, BondChunk *__restrict c, double s0)
  {
    const double *dx = c->dx, *dy = c->dy, *dz = c->dz, *inv_r0 = c->inv_r0, *coef = c->coef;
    double *fx = c->fx, *fy = c->fy, *fz = c->fz, *stretch = c->stretch;
    long nbreak = 0;
    for (int q = 0; q < n; q++) {
      const double r = std::sqrt(dx[q] * dx[q] + dy[q] * dy[q] + dz[q] * dz[q]);
      double s = r * inv_r0[q] - 1.0;
      // |r - r0| = |s| r0 below peri/pmb's NEAR_ZERO
      s = std::fabs(s) < kPmbNearZero * inv_r0[q] ? 0.0 : s;
      const double z = r > 0.0 ? 0.0 : 1.0;
      const double inv_r = 1.0 / (r + z);
      nbreak += (long) (s > s0 ? 1.0 : 0.0);
      const double fb = coef[q] * s * inv_r * (1.0 - z);
      fx[q] = dx[q] * fb;
      fy[q] = dy[q] * fb;
      fz[q] = dz[q] * fb;
      stretch[q] = s;
    }
    return (int) nbreak;
  }

  // the clone the load-time resolver picks: the highest level the CPU supports (macros such
  // as __AVX512F__ describe the translation unit, not the clone, so they cannot tell)
  const char *isa_name()
  {
#if defined(PDFRAC_CLONES_ACTIVE)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4 (AVX-512)";
    if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3 (AVX2)";
    return "x86-64 (SSE2)";
#elif defined(__AVX512F__)
    return "AVX-512";
#elif defined(__AVX2__)
    return "AVX2";
#elif defined(__SSE2__)
    return "SSE2";
#else
    return "the compiler's default instruction set";
#endif
  }
}    // namespace

int chunk_critical_stretch(int n, BondChunk &c)
{
  return critical_kernel(n, &c);
}

int chunk_pmb_stretch(int n, BondChunk &c, double s0)
{
  return pmb_kernel(n, &c, s0);
}

const char *chunk_kernel_isa()
{
  return isa_name();
}

}    // namespace pdfrac
