// PDFRAC bench: what the standalone loop programs (bench/ideal, bench/stencil) share: a
// steady clock in seconds and zeroed 64-byte-aligned arrays (freed with free()).
#ifndef PDFRAC_BENCH_STANDALONE_H
#define PDFRAC_BENCH_STANDALONE_H

#include <chrono>
#include <cstdlib>
#include <cstring>

namespace pdfrac_bench {

using Clock = std::chrono::steady_clock;

inline double secs(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

template <class T> T *aligned(size_t n)
{
  void *ptr = nullptr;
  if (posix_memalign(&ptr, 64, sizeof(T) * (n ? n : 1))) exit(3);
  memset(ptr, 0, sizeof(T) * n);
  return (T *) ptr;
}

}    // namespace pdfrac_bench

#endif
