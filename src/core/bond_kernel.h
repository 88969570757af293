/* PDFRAC: the arithmetic of the bond loop on a chunk of bonds.
   The bond loop gathers a chunk of bonds (scalar), hands the contiguous arrays to one of
   these kernels, then scatters the forces (scalar). The kernels hold the square root and
   the division, the limit of a scalar loop, and are written so that compilers vectorise
   them; on x86-64 with GCC they are compiled for several instruction sets and the best
   one is picked when the library loads. */
#ifndef PDFRAC_CORE_BOND_KERNEL_H
#define PDFRAC_CORE_BOND_KERNEL_H

namespace pdfrac {

// structure-of-arrays scratch for up to kSize bonds of one node
struct BondChunk {
  static constexpr int kSize = 32;
  alignas(64) double rsq[kSize];        // |x_j - x_i|^2
  alignas(64) double inv_r0[kSize];     // 1 / |xi|
  alignas(64) double coef[kSize];       // c w: bond force per unit stretch and volume^2
  alignas(64) double s0[kSize];         // threshold: the bond breaks when s > s0
  alignas(64) double stretch[kSize];    // out: s = |x_j - x_i| / |xi| - 1
  alignas(64) double fscale[kSize];     // out: c w s / r (0 for a bond that breaks first)
};

// Silling's law: a bond with s > s0 breaks before it carries force.
// Returns the number of bonds of the chunk with s > s0.
int chunk_critical_stretch(int n, BondChunk &c);

// peri/pmb's order: the bond carries this step's force, then breaks if s > s0; a stretch
// with |r - r0| below 2.2204e-16 counts as 0, as in peri/pmb. Returns the number with s > s0.
int chunk_pmb_stretch(int n, BondChunk &c);

// the instruction set the kernels run with on this machine ("avx512", "avx2", "sse2", ...)
const char *chunk_kernel_isa();

}    // namespace pdfrac

#endif
