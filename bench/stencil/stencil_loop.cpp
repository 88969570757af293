// PDFRAC bench/stencil: the package's bond loop against a lattice-stencil loop on the same
// block, no LAMMPS around either.
//
// The block is a piece of a fine zone: NX x NY x NZ nodes of a simple cubic lattice of
// spacing a, free faces, horizon delta = m a, bonds to every node within delta + a/2 with
// the linear partial-volume weight w = min(1, (delta + a/2 - r)/a), c V w per bond, one
// critical stretch S0 (CriticalStretch: a bond over it breaks before it carries force).
// The deformed positions hold a smooth field and a shear band in which bonds break.
//
//   package : pdfrac::run_bond_loop of src/core/bond_loop.h with its chunk kernels
//             (src/core/bond_kernel.cpp) on the storage pd/bond gives it: rows of partners
//             (local indices, each bond on the node from which it points into the lower half
//             space, z first, as FixPDFamily stores it) and uint16 geometry indices into a
//             table of BondCoef, x and f 3 per node, the partners' rows of four
//   stencil : the nodes' positions packed each step into a padded grid (x, y, z arrays); the
//             partner of node c along offset k of the half stencil (upper half space) is
//             c + o_k, its coefficients are those of k, its state one byte in the array of k
//             (contiguous in c), so loads, arithmetic and the partners' stores are whole
//             vectors; the grid's forces are unpacked into f 3 per node. Pack and unpack are
//             in its time. Three variants:
//     stencil-row          one loop per grid row over the offsets and, innermost, the row's
//                          nodes, the row's own forces in a row buffer; plain C++ that the
//                          compiler vectorises, one clone per instruction set (as the
//                          package's kernels: core/vector_clones.h)
//     stencil-avx512       8 nodes of a row at a time, their positions and own forces in
//                          registers over all offsets (AVX-512 intrinsics: -march=native
//                          builds on CPUs with AVX-512 only)
//     stencil-avx512-rsqrt the same with 1/r from vrsqrt14pd and two Newton steps, no square
//                          root and no division
//
// All start from the same state, must break the same bonds in the first evaluation and give
// the same forces to round-off (max |f_s - f_p| / max |f_p| <= 1e-13, 1e-12 for the AVX-512
// loops, whose fused multiply-adds round once where the package's kernel rounds twice); exit
// status 2 if not. Then each is timed over R evaluations, interleaved (the fastest reported),
// in ns per intact bond.
//
// Build (from the repository's top), the package's flags (stencil-row only), then with
// -march=native (all three), as bench/stencil/run.sh does:
//   g++ -O3 -fno-math-errno -std=c++11 [-march=native] -I src -o stencil_loop
//       bench/stencil/stencil_loop.cpp src/core/bond_kernel.cpp src/core/damage_law.cpp
// Usage: stencil_loop [--nx N --ny N --nz N] [-m M] [-r REPEAT]   (default 160 80 36, 4, 5:
// one rank's share of the fine zone of examples/impact/in.impact-graded)

#include "core/bond_loop.h"
#include "core/vector_clones.h"
#include "../standalone.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>
#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace {

const double A_LAT = 1.25e-4;    // the impact deck's finest spacing (m)
const double C_MICRO = 1.0e20;
const double S0 = 2.0e-3;
const double PI = 3.14159265358979323846;

using pdfrac_bench::Clock;
using pdfrac_bench::secs;

using pdfrac_bench::aligned;

struct Offset {
  int ox, oy, oz;
  double r0, w;
};

struct Block {
  int nx, ny, nz, m, n;
  double V, delta;
  std::vector<double> x;    // deformed positions, 3 per node, x fastest
  std::vector<Offset> half_up, half_down;
  int node(int i, int j, int k) const { return i + nx * (j + ny * k); }
};

double weight(double r, double delta)
{
  return std::min(1.0, (delta + 0.5 * A_LAT - r) / A_LAT);
}

Block make_block(int nx, int ny, int nz, int m)
{
  Block b;
  b.nx = nx;
  b.ny = ny;
  b.nz = nz;
  b.m = m;
  b.n = nx * ny * nz;
  b.V = A_LAT * A_LAT * A_LAT;
  b.delta = m * A_LAT;
  const double cut = b.delta + 0.5 * A_LAT;
  for (int oz = -m; oz <= m; oz++)
    for (int oy = -m; oy <= m; oy++)
      for (int ox = -m; ox <= m; ox++) {
        const double r = A_LAT * std::sqrt((double) (ox * ox + oy * oy + oz * oz));
        if (r == 0.0 || r > cut * (1.0 + 1e-12)) continue;
        const Offset o{ox, oy, oz, r, weight(r, b.delta)};
        const bool up = oz > 0 || (oz == 0 && (oy > 0 || (oy == 0 && ox > 0)));
        (up ? b.half_up : b.half_down).push_back(o);
      }
  // FixPDFamily's order: z first
  std::stable_sort(b.half_down.begin(), b.half_down.end(),
                   [](const Offset &p, const Offset &q) { return p.oz < q.oz; });
  // a smooth field (strains ~1e-3) and a shear band across x = L/2 where bonds break
  b.x.resize(3 * (size_t) b.n);
  const double Lx = nx * A_LAT, Ly = ny * A_LAT;
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        const double X = i * A_LAT, Y = j * A_LAT, Z = k * A_LAT;
        const double ux = 2e-3 * Lx / (2 * PI) * std::sin(2 * PI * Y / Ly);
        const double uy = 1e-3 * Ly / (2 * PI) * std::cos(2 * PI * X / Lx);
        const double uz = 3.0 * A_LAT * 1e-2 * std::tanh((X - 0.5 * Lx) / (1.5 * A_LAT));
        const size_t q = 3 * (size_t) b.node(i, j, k);
        b.x[q] = X + ux;
        b.x[q + 1] = Y + uy;
        b.x[q + 2] = Z + uz;
      }
  return b;
}

// ------------------------------------------------------------------ the package's loop
struct PackageData {
  int n, maxbond;
  double *x, *f, *vfrac, *s0;
  int *type, *nbond, *zeros, *tag;
  int **partner;
  uint16_t **gindex;
  std::vector<int> partner_store;
  std::vector<uint16_t> gindex_store;
  std::vector<int *> prow;
  std::vector<uint16_t *> grow;
  std::vector<pdfrac::BondCoef> coefs;
  std::vector<double> rows_store;
  double *rows;
  long nbonds;
};

PackageData package_setup(const Block &b)
{
  PackageData d;
  d.n = b.n;
  d.maxbond = (int) b.half_down.size();
  for (double **a : {&d.x, &d.f}) *a = aligned<double>(3 * (size_t) b.n);
  for (double **a : {&d.vfrac, &d.s0}) *a = aligned<double>(b.n);
  for (int **a : {&d.type, &d.nbond, &d.zeros, &d.tag}) *a = aligned<int>(b.n);
  memcpy(d.x, b.x.data(), sizeof(double) * 3 * b.n);
  for (int i = 0; i < b.n; i++) {
    d.vfrac[i] = b.V;
    d.type[i] = 1;
    d.tag[i] = i + 1;
  }
  // the table: one entry per offset length (all weights are functions of r0)
  std::map<double, int> entry;
  for (const Offset &o : b.half_down) entry[o.r0] = 0;
  for (auto &e : entry) {
    e.second = (int) d.coefs.size();
    const double r0 = e.first, cw = C_MICRO * weight(r0, b.delta);
    const pdfrac::BondCoef c{1.0 / r0, cw, cw * b.V, S0, 0.0, r0, weight(r0, b.delta),
                             false,    0,  b.V};
    d.coefs.push_back(c);
    d.coefs.push_back(c);
    d.coefs.back().nofail = true;
  }
  d.partner_store.resize((size_t) b.n * d.maxbond);
  d.gindex_store.resize((size_t) b.n * d.maxbond);
  d.nbonds = 0;
  for (int k = 0; k < b.nz; k++)
    for (int j = 0; j < b.ny; j++)
      for (int i = 0; i < b.nx; i++) {
        const int c = b.node(i, j, k);
        int *pj = &d.partner_store[(size_t) c * d.maxbond];
        uint16_t *gi = &d.gindex_store[(size_t) c * d.maxbond];
        int nb = 0;
        for (const Offset &o : b.half_down) {
          const int pi = i + o.ox, pjj = j + o.oy, pk = k + o.oz;
          if (pi < 0 || pi >= b.nx || pjj < 0 || pjj >= b.ny || pk < 0 || pk >= b.nz) continue;
          pj[nb] = b.node(pi, pjj, pk);
          gi[nb] = (uint16_t) entry[o.r0];    // (2k: the entry, 2k + 1 its no-fail twin)
          nb++;
        }
        d.nbond[c] = nb;
        d.nbonds += nb;
      }
  d.prow.resize(b.n);
  d.grow.resize(b.n);
  for (int i = 0; i < b.n; i++) {
    d.prow[i] = &d.partner_store[(size_t) i * d.maxbond];
    d.grow[i] = &d.gindex_store[(size_t) i * d.maxbond];
  }
  d.partner = d.prow.data();
  d.gindex = d.grow.data();
  d.rows_store.resize(4 * (size_t) b.n + 4);
  const auto at = reinterpret_cast<std::uintptr_t>(d.rows_store.data());
  d.rows = reinterpret_cast<double *>((at + 31) & ~(std::uintptr_t) 31);
  return d;
}

long package_force(PackageData &d)
{
  // (value-initialised: no node damage, energy or virial; compat pmb's fields unused)
  pdfrac::BondLoopInput<int> in{};
  in.x = d.x;
  in.vfrac = d.vfrac;
  in.s0node = d.s0;
  in.type = d.type;
  in.tag = d.tag;
  in.nall = d.n;
  in.nbond = d.nbond;
  in.partner = d.partner;
  in.no_bonds_before = d.zeros;
  in.maxbond = d.maxbond;
  in.uniform_volume = true;
  memset(d.f, 0, sizeof(double) * 3 * d.n);
  double *f[1] = {d.f};
  pdfrac::BondLoopOutput out;
  out.f = f;
  out.partner = d.rows;
  const pdfrac::TableGeometry geometry{d.coefs.data(), d.gindex};
  auto remove = [&d](int i, const int *bb, int nb) {
    for (int q = nb - 1; q >= 0; q--) {
      const int last = --d.nbond[i];
      d.partner[i][bb[q]] = d.partner[i][last];
      d.gindex[i][bb[q]] = d.gindex[i][last];
    }
  };
  pdfrac::run_bond_loop<3, pdfrac::CriticalStretch, pdfrac::LinearBondForce, pdfrac::TableGeometry,
                        0, 1>(in, 0, d.n, out, geometry, remove);
  return out.nbreak;
}

// ------------------------------------------------------------------ the stencil loop
struct StencilData {
  int nx, ny, nz, P, gx, gy, gz, K;
  long ncell;
  double *X, *Y, *Z, *FX, *FY, *FZ;    // padded grid
  unsigned char *state;                // K x ncell: 1 intact
  std::vector<long> off;               // grid offset of each stencil entry
  std::vector<double> inv_r0, coef_v;
  double *x, *f;    // the nodes, 3 per node (as atom->x, atom->f)
  long nbonds;
  long cell(int i, int j, int k) const { return (i + P) + gx * ((j + P) + (long) gy * (k + P)); }
};

StencilData stencil_setup(const Block &b)
{
  StencilData d;
  d.nx = b.nx;
  d.ny = b.ny;
  d.nz = b.nz;
  d.P = b.m;
  // (each row padded to whole vectors of 8: the AVX-512 loops' last block of a row reads and
  // writes only empty cells past it)
  d.gx = (b.nx + 7) / 8 * 8 + 2 * d.P;
  d.gy = b.ny + 2 * d.P;
  d.gz = b.nz + 2 * d.P;
  d.ncell = (long) d.gx * d.gy * d.gz;
  d.K = (int) b.half_up.size();
  for (double **a : {&d.X, &d.Y, &d.Z, &d.FX, &d.FY, &d.FZ}) *a = aligned<double>(d.ncell);
  d.state = aligned<unsigned char>((size_t) d.K * d.ncell);
  for (double **a : {&d.x, &d.f}) *a = aligned<double>(3 * (size_t) b.n);
  memcpy(d.x, b.x.data(), sizeof(double) * 3 * b.n);
  // empty cells: their lattice positions (finite, never coincident), no bond to them
  for (int k = -d.P; k < b.nz + d.P; k++)
    for (int j = -d.P; j < b.ny + d.P; j++)
      for (int i = -d.P; i < d.gx - d.P; i++) {
        const long c = d.cell(i, j, k);
        d.X[c] = i * A_LAT;
        d.Y[c] = j * A_LAT;
        d.Z[c] = k * A_LAT;
      }
  d.nbonds = 0;
  for (int q = 0; q < d.K; q++) {
    const Offset &o = b.half_up[q];
    d.off.push_back(o.ox + d.gx * (o.oy + (long) d.gy * o.oz));
    d.inv_r0.push_back(1.0 / o.r0);
    d.coef_v.push_back(C_MICRO * o.w * b.V);
    unsigned char *st = d.state + (size_t) q * d.ncell;
    for (int k = 0; k < b.nz; k++)
      for (int j = 0; j < b.ny; j++)
        for (int i = 0; i < b.nx; i++) {
          const int pi = i + o.ox, pj = j + o.oy, pk = k + o.oz;
          const bool in = pi >= 0 && pi < b.nx && pj >= 0 && pj < b.ny && pk >= 0 && pk < b.nz;
          st[d.cell(i, j, k)] = in ? 1 : 0;
          d.nbonds += in ? 1 : 0;
        }
  }
  return d;
}

// the stencil's variants: the row loop (portable, vectorised by the compiler, one clone per
// instruction set as the package's kernels), the register-blocked loop in AVX-512
// intrinsics (-march=native builds on CPUs with AVX-512), and the same with 1/r from
// vrsqrt14pd and two Newton steps instead of the square root and the division
enum Variant { ROW, AVX512, AVX512_RSQRT };
const char *variant_name(Variant v)
{
  return v == ROW ? "stencil-row" : (v == AVX512 ? "stencil-avx512" : "stencil-avx512-rsqrt");
}

// what a row of the grid reads and writes
struct RowArgs {
  int n, K;
  long c0, ncell;
  const long *off;
  const double *inv_r0, *coef_v;
  double s0;
  const double *X, *Y, *Z;
  double *FX, *FY, *FZ;
  unsigned char *state;
};

// one grid row: the nodes c0 ... c0 + n - 1 and their bonds along every offset of the half
// stencil; the row's own forces in sx, sy, sz, the partners' straight into the grid. The
// arithmetic is the package's kernel's (core/bond_kernel.cpp, critical_kernel)
// (the arrays as parameters of their own: GCC 12 does not vectorise the loop when it reads
// them from a struct)
PDFRAC_VECTOR_CLONES __attribute__((noinline)) long
stencil_row_loop(int n, long c0, int K, const long *off, const double *inv_r0, const double *coef_v,
                 double s0, long ncell, const double *__restrict X, const double *__restrict Y,
                 const double *__restrict Z, double *__restrict FX, double *__restrict FY,
                 double *__restrict FZ, unsigned char *__restrict state, double *__restrict sx,
                 double *__restrict sy, double *__restrict sz)
{
  long nbreak = 0;
  const double *__restrict xi = X + c0, *__restrict yi = Y + c0, *__restrict zi = Z + c0;
  for (int q = 0; q < n; q++) sx[q] = sy[q] = sz[q] = 0.0;
  for (int k = 0; k < K; k++) {
    const long o = off[k];
    const double ir0 = inv_r0[k], cv = coef_v[k];
    const double *__restrict xj = X + c0 + o, *__restrict yj = Y + c0 + o,
                             *__restrict zj = Z + c0 + o;
    double *__restrict fxj = FX + c0 + o, *__restrict fyj = FY + c0 + o,
                       *__restrict fzj = FZ + c0 + o;
    unsigned char *__restrict st = state + (size_t) k * ncell + c0;
    for (int q = 0; q < n; q++) {
      const double dx = xj[q] - xi[q], dy = yj[q] - yi[q], dz = zj[q] - zi[q];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double s = r * ir0 - 1.0;
      const double z = r > 0.0 ? 0.0 : 1.0;
      const double inv_r = 1.0 / (r + z);
      const int intact = st[q];
      const int over = s > s0 ? 1 : 0;
      const int keep = intact & (over ^ 1);
      nbreak += intact & over;
      st[q] = (unsigned char) keep;
      const double fb = cv * s * inv_r * ((1.0 - z) * (double) keep);
      const double tx = dx * fb, ty = dy * fb, tz = dz * fb;
      sx[q] += tx;
      sy[q] += ty;
      sz[q] += tz;
      fxj[q] -= tx;
      fyj[q] -= ty;
      fzj[q] -= tz;
    }
  }
  return nbreak;
}

long stencil_row(const RowArgs &a, double *sx, double *sy, double *sz)
{
  return stencil_row_loop(a.n, a.c0, a.K, a.off, a.inv_r0, a.coef_v, a.s0, a.ncell, a.X, a.Y, a.Z,
                          a.FX, a.FY, a.FZ, a.state, sx, sy, sz);
}

#ifdef __AVX512F__
// the register-blocked row: 8 nodes per vector, their positions and own forces in registers
// over all offsets; only the partners' positions and forces and the bonds' states go
// through memory (the grid's rows are padded so that the cells past a row up to a multiple of
// 8 are empty)
template <int RSQ> __attribute__((noinline)) long stencil_row_avx512(const RowArgs &a)
{
  long nbreak = 0;
  const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd(), s0v = _mm512_set1_pd(a.s0);
  const __m512d half = _mm512_set1_pd(0.5), three_half = _mm512_set1_pd(1.5);
  for (int q0 = 0; q0 < a.n; q0 += 8) {
    const long c = a.c0 + q0;
    const __m512d xi = _mm512_loadu_pd(a.X + c), yi = _mm512_loadu_pd(a.Y + c),
                  zi = _mm512_loadu_pd(a.Z + c);
    __m512d ax = zero, ay = zero, az = zero;
    for (int k = 0; k < a.K; k++) {
      const long o = c + a.off[k];
      unsigned char *st = a.state + (size_t) k * a.ncell + c;
      const __m512i st8 = _mm512_cvtepu8_epi64(_mm_loadl_epi64((const __m128i *) st));
      const __mmask8 intact = _mm512_test_epi64_mask(st8, st8);
      if (!intact) continue;
      const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(a.X + o), xi);
      const __m512d dy = _mm512_sub_pd(_mm512_loadu_pd(a.Y + o), yi);
      const __m512d dz = _mm512_sub_pd(_mm512_loadu_pd(a.Z + o), zi);
      const __m512d rsq = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
      __m512d r, inv_r = zero;
      if (RSQ) {
        __m512d y = _mm512_rsqrt14_pd(rsq);
        const __m512d hx = _mm512_mul_pd(half, rsq);
        y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hx, _mm512_mul_pd(y, y), three_half));
        y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hx, _mm512_mul_pd(y, y), three_half));
        inv_r = y;
        r = _mm512_mul_pd(rsq, y);
      } else
        r = _mm512_sqrt_pd(rsq);
      const __m512d s = _mm512_fmsub_pd(r, _mm512_set1_pd(a.inv_r0[k]), one);
      const __mmask8 over = _mm512_cmp_pd_mask(s, s0v, _CMP_GT_OQ) & intact;
      const __mmask8 keep = intact & ~over & _mm512_cmp_pd_mask(r, zero, _CMP_GT_OQ);
      if (over) {
        nbreak += __builtin_popcount((unsigned) over);
        const __m512i kept = _mm512_maskz_mov_epi64(intact & ~over, _mm512_set1_epi64(1));
        _mm_storel_epi64((__m128i *) st, _mm512_cvtepi64_epi8(kept));
      }
      const __m512d cs = _mm512_mul_pd(_mm512_set1_pd(a.coef_v[k]), s);
      const __m512d fb =
          RSQ ? _mm512_maskz_mul_pd(keep, cs, inv_r) : _mm512_maskz_div_pd(keep, cs, r);
      const __m512d tx = _mm512_mul_pd(dx, fb), ty = _mm512_mul_pd(dy, fb),
                    tz = _mm512_mul_pd(dz, fb);
      ax = _mm512_add_pd(ax, tx);
      ay = _mm512_add_pd(ay, ty);
      az = _mm512_add_pd(az, tz);
      _mm512_storeu_pd(a.FX + o, _mm512_sub_pd(_mm512_loadu_pd(a.FX + o), tx));
      _mm512_storeu_pd(a.FY + o, _mm512_sub_pd(_mm512_loadu_pd(a.FY + o), ty));
      _mm512_storeu_pd(a.FZ + o, _mm512_sub_pd(_mm512_loadu_pd(a.FZ + o), tz));
    }
    _mm512_storeu_pd(a.FX + c, _mm512_add_pd(_mm512_loadu_pd(a.FX + c), ax));
    _mm512_storeu_pd(a.FY + c, _mm512_add_pd(_mm512_loadu_pd(a.FY + c), ay));
    _mm512_storeu_pd(a.FZ + c, _mm512_add_pd(_mm512_loadu_pd(a.FZ + c), az));
  }
  return nbreak;
}
#endif

bool variant_available(Variant v)
{
#ifdef __AVX512F__
  (void) v;
  return true;
#else
  return v == ROW;
#endif
}

// one evaluation: pack the positions, the rows, unpack the forces
long stencil_force(StencilData &d, Variant v, std::vector<double> &rowbuf)
{
  // pack: the nodes' positions into the grid (the node of lattice site (i, j, k) is
  // i + nx (j + ny k) here; in the package a map from the site to the local index)
  for (int k = 0; k < d.nz; k++)
    for (int j = 0; j < d.ny; j++) {
      const long c0 = d.cell(0, j, k);
      const double *xn = d.x + 3 * ((size_t) d.nx * (j + (size_t) d.ny * k));
      for (int i = 0; i < d.nx; i++) {
        d.X[c0 + i] = xn[3 * i];
        d.Y[c0 + i] = xn[3 * i + 1];
        d.Z[c0 + i] = xn[3 * i + 2];
      }
    }
  memset(d.FX, 0, sizeof(double) * d.ncell);
  memset(d.FY, 0, sizeof(double) * d.ncell);
  memset(d.FZ, 0, sizeof(double) * d.ncell);
  double *sx = rowbuf.data(), *sy = sx + d.nx, *sz = sy + d.nx;
  RowArgs a{d.nx, d.K, 0,    d.ncell, d.off.data(), d.inv_r0.data(), d.coef_v.data(), S0, d.X,
            d.Y,  d.Z, d.FX, d.FY,    d.FZ,         d.state};
  long nbreak = 0;
  for (int k = 0; k < d.nz; k++)
    for (int j = 0; j < d.ny; j++) {
      a.c0 = d.cell(0, j, k);
#ifdef __AVX512F__
      if (v != ROW) {
        nbreak += v == AVX512 ? stencil_row_avx512<0>(a) : stencil_row_avx512<1>(a);
        continue;
      }
#endif
      nbreak += stencil_row(a, sx, sy, sz);
      for (int i = 0; i < d.nx; i++) {
        d.FX[a.c0 + i] += sx[i];
        d.FY[a.c0 + i] += sy[i];
        d.FZ[a.c0 + i] += sz[i];
      }
    }
  // unpack: the grid's forces to the nodes
  for (int k = 0; k < d.nz; k++)
    for (int j = 0; j < d.ny; j++) {
      const long c0 = d.cell(0, j, k);
      double *fn = d.f + 3 * ((size_t) d.nx * (j + (size_t) d.ny * k));
      for (int i = 0; i < d.nx; i++) {
        fn[3 * i] = d.FX[c0 + i];
        fn[3 * i + 1] = d.FY[c0 + i];
        fn[3 * i + 2] = d.FZ[c0 + i];
      }
    }
  return nbreak;
}

}    // namespace

int main(int argc, char **argv)
{
  int nx = 160, ny = 80, nz = 36, m = 4, repeat = 5;
  for (int a = 1; a < argc; a++) {
    const std::string opt = argv[a];
    if (a + 1 >= argc) {
      fprintf(stderr, "usage: stencil_loop [--nx N --ny N --nz N] [-m M] [-r REPEAT]\n");
      return 1;
    }
    const int v = atoi(argv[++a]);
    if (opt == "--nx")
      nx = v;
    else if (opt == "--ny")
      ny = v;
    else if (opt == "--nz")
      nz = v;
    else if (opt == "-m")
      m = v;
    else if (opt == "-r")
      repeat = v;
    else {
      fprintf(stderr, "stencil_loop: unknown option %s\n", opt.c_str());
      return 1;
    }
  }
  if (nx < 1 || ny < 1 || nz < 1 || m < 1 || repeat < 1) {
    fprintf(stderr, "stencil_loop: sizes, m and repeats must be positive\n");
    return 1;
  }
  const Block b = make_block(nx, ny, nz, m);
  PackageData pd = package_setup(b);
  std::vector<double> rowbuf(3 * (size_t) nx);
  std::vector<Variant> variants;
  for (Variant v : {ROW, AVX512, AVX512_RSQRT})
    if (variant_available(v)) variants.push_back(v);
  std::vector<StencilData> sd;
  for (size_t q = 0; q < variants.size(); q++) sd.push_back(stencil_setup(b));
  printf("block %d x %d x %d nodes (%d), m = %d: %d bonds per interior node, %ld bonds; "
         "package's bond kernel %s\n",
         nx, ny, nz, b.n, m, sd[0].K, sd[0].nbonds, pdfrac::chunk_kernel_isa());
  bool ok = sd[0].nbonds == pd.nbonds;
  if (!ok) fprintf(stderr, "FAIL: the package holds %ld bonds\n", pd.nbonds);
  // the first evaluation breaks the bonds of the shear band: the same ones in every loop
  const long broke = package_force(pd);
  double fmax = 0.0;
  for (size_t q = 0; q < 3 * (size_t) b.n; q++) fmax = std::max(fmax, std::fabs(pd.f[q]));
  for (size_t v = 0; v < variants.size(); v++) {
    const long bv = stencil_force(sd[v], variants[v], rowbuf);
    double dmax = 0.0;
    for (size_t q = 0; q < 3 * (size_t) b.n; q++)
      dmax = std::max(dmax, std::fabs(pd.f[q] - sd[v].f[q]));
    // (the AVX-512 loops fuse multiply-adds that the package's kernel rounds twice)
    const double tol = variants[v] == ROW ? 1e-13 : 1e-12;
    const bool same = bv == broke && dmax <= tol * fmax;
    printf("%-22s %ld of %ld bonds broke (package %ld), max |f - f_package| / max |f_package| "
           "= %.2g (tolerance %.0g): %s\n",
           variant_name(variants[v]), bv, pd.nbonds, broke, dmax / fmax, tol,
           same ? "same" : "DIFFERENT");
    ok = ok && same;
  }
  if (broke == 0) {
    fprintf(stderr, "FAIL: no bond broke: the check of the states is empty\n");
    ok = false;
  }
  // timing: the fastest of the repeats, the loops interleaved
  std::vector<double> best(variants.size() + 1, 1e300);
  for (int r = 0; r < repeat; r++) {
    auto t0 = Clock::now();
    package_force(pd);
    best[0] = std::min(best[0], secs(t0, Clock::now()));
    for (size_t v = 0; v < variants.size(); v++) {
      auto t1 = Clock::now();
      stencil_force(sd[v], variants[v], rowbuf);
      best[v + 1] = std::min(best[v + 1], secs(t1, Clock::now()));
    }
  }
  const double nb = (double) (pd.nbonds - broke);
  printf(
      "\n| loop | s per evaluation | ns per intact bond | package / loop |\n|---|---|---|---|\n");
  printf("| package | %.4f | %.2f | 1.00 |\n", best[0], 1e9 * best[0] / nb);
  for (size_t v = 0; v < variants.size(); v++)
    printf("| %s | %.4f | %.2f | %.2f |\n", variant_name(variants[v]), best[v + 1],
           1e9 * best[v + 1] / nb, best[0] / best[v + 1]);
  printf("(stencil times include packing the positions into the grid and unpacking the forces)\n");
  if (!ok) {
    fprintf(stderr, "FAIL: a stencil loop disagrees with the package's loop\n");
    return 2;
  }
  return 0;
}
