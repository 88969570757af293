/* PDFRAC: chunk kernels of the bond loop (see bond_kernel.h) */

#include "core/bond_kernel.h"

#include <cmath>

// GCC on x86-64 Linux: one clone per instruction-set level, chosen at load time (ifunc)
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) &&       \
    !defined(PDFRAC_NO_CLONES)
#define PDFRAC_VECTOR_CLONES                                                                       \
  __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define PDFRAC_VECTOR_CLONES
#endif

namespace pdfrac {

namespace {
  constexpr double kPmbNearZero = 2.2204e-016;

  PDFRAC_VECTOR_CLONES int critical_kernel(int n, const double *__restrict rsq,
                                           const double *__restrict inv_r0,
                                           const double *__restrict coef,
                                           const double *__restrict s0, double *__restrict stretch,
                                           double *__restrict fscale)
  {
    int nbreak = 0;
    for (int q = 0; q < n; q++) {
      const double r = std::sqrt(rsq[q]);
      const double s = r * inv_r0[q] - 1.0;
      // coincident nodes carry no force
      const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
      const bool breaks = s > s0[q];
      stretch[q] = s;
      fscale[q] = breaks ? 0.0 : coef[q] * s * inv_r;
      nbreak += breaks ? 1 : 0;
    }
    return nbreak;
  }

  PDFRAC_VECTOR_CLONES int pmb_kernel(int n, const double *__restrict rsq,
                                      const double *__restrict inv_r0,
                                      const double *__restrict coef, const double *__restrict s0,
                                      double *__restrict stretch, double *__restrict fscale)
  {
    int nbreak = 0;
    for (int q = 0; q < n; q++) {
      const double r = std::sqrt(rsq[q]);
      double s = r * inv_r0[q] - 1.0;
      // |r - r0| = |s| r0 below peri/pmb's NEAR_ZERO
      s = std::fabs(s) < kPmbNearZero * inv_r0[q] ? 0.0 : s;
      const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
      stretch[q] = s;
      fscale[q] = coef[q] * s * inv_r;
      nbreak += s > s0[q] ? 1 : 0;
    }
    return nbreak;
  }

  PDFRAC_VECTOR_CLONES const char *isa_name()
  {
#if defined(__AVX512F__)
    return "avx512";
#elif defined(__AVX2__)
    return "avx2";
#elif defined(__SSE2__)
    return "sse2";
#else
    return "generic";
#endif
  }
}    // namespace

int chunk_critical_stretch(int n, BondChunk &c)
{
  return critical_kernel(n, c.rsq, c.inv_r0, c.coef, c.s0, c.stretch, c.fscale);
}

int chunk_pmb_stretch(int n, BondChunk &c)
{
  return pmb_kernel(n, c.rsq, c.inv_r0, c.coef, c.s0, c.stretch, c.fscale);
}

const char *chunk_kernel_isa()
{
  return isa_name();
}

}    // namespace pdfrac
