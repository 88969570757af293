/* PDFRAC: the arithmetic of the bond loop on a chunk of bonds.
   The bond loop gathers a chunk of bonds (scalar), hands the contiguous arrays to one of
   these kernels, then scatters the forces (scalar). The kernels hold the square root and
   the division, the limit of a scalar loop, and are written so that compilers vectorise
   them; on x86-64 with GCC they are compiled for several instruction sets and the best
   one is picked when the library loads. */
#ifndef PDFRAC_CORE_BOND_KERNEL_H
#define PDFRAC_CORE_BOND_KERNEL_H

namespace pdfrac {

// structure-of-arrays scratch for up to kSize bonds of one node. The kernels run over a
// multiple of kLanes entries: entries past the chunk's bonds must hold finite values and
// a threshold that no stretch exceeds (clear() sets them up once, kNever).
struct BondChunk {
  static constexpr int kSize = 64;
  // (four doubles, an AVX2 vector: rows are short after breaking, padding to 8 cost more)
  static constexpr int kLanes = 4;
  // one cache line of padding: no two arrays 4 KiB apart (load/store aliasing)
  static constexpr int kPad = kSize + 8;
  static constexpr double kNever = 1.0e300;
  alignas(64) double dx[kPad], dy[kPad], dz[kPad];    // in: x_j - x_i
  alignas(64) double inv_r0[kPad];                    // in: 1 / |xi|
  alignas(64) double coef[kPad];                      // in: c w (times V if volumes are equal)
  alignas(64) double s0[kPad];                        // in: breaks when s > s0
  alignas(64) double fx[kPad], fy[kPad], fz[kPad];    // out: (x_j - x_i) coef s / r
  alignas(64) double stretch[kPad];                   // out: s = |x_j - x_i| / |xi| - 1
  alignas(64) double s00[kPad], alpha[kPad];          // peri/pmb: next s0 = s00 - alpha s
  void clear();
  // n rounded up to whole vectors, the tail made harmless: a bond of zero stretch that
  // never breaks
  int padded(int n)
  {
    const int n8 = (n + kLanes - 1) / kLanes * kLanes;
    for (int q = n; q < n8; q++) {
      dx[q] = inv_r0[q] = 1.0;
      dy[q] = dz[q] = 0.0;
      s0[q] = kNever;
    }
    return n8;
  }
};

// Silling's law: a bond with s > s0 breaks before it carries force (f = 0).
// Returns the number of the n entries with s > s0; n is a multiple of kLanes.
int chunk_critical_stretch(int n, BondChunk &c);

// peri/pmb's order: the bond carries this step's force (whatever its stretch), breaking is
// decided afterwards; a stretch with |r - r0| below 2.2204e-16 counts as 0, as in peri/pmb.
// Returns the number of entries with s > s0, one threshold for all (the tail that padded()
// made has s = 0: counted only if s0 < 0, when the row's bonds all break).
int chunk_pmb_stretch(int n, BondChunk &c, double s0);

// the instruction set the kernels run with on this machine, for the log
const char *chunk_kernel_isa();

}    // namespace pdfrac

#endif
