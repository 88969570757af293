/* PDFRAC: the lattice stencil (see lattice_stencil.h) */

#include "core/lattice_stencil.h"

#include "core/damage_law.h"
#include "core/vector_clones.h"

#include <cmath>
#if defined(PDFRAC_CLONES_ACTIVE)
#include <immintrin.h>
#endif

namespace pdfrac {

// (C++11: the definitions of the constants that are bound to references)
constexpr std::uint16_t LatticeStencil::kNoEntry;
constexpr double LatticeStencil::kSameCoefficient;
constexpr int LatticeStencil::kRowPad;

namespace {

  // one grid row: its n nodes' bonds along every offset k with intact bonds (cnt[k] > 0),
  // the row's own forces summed in sx, sy, sz, the partners' straight into the grid; a bond
  // that breaks gets state 2, nbk[k] counts them. The arithmetic is that of the row loop's
  // critical-stretch kernel (core/bond_kernel.cpp), with the volume in the coefficient.
  // EV: each node's sums of its bonds' energy c w s^2 r0 V / 2 and of d f (virial) in
  // e0[q] ... e6[q] (ev[m n + q] of stencil_row_ev).
  // (The arrays are parameters of their own: GCC does not vectorise the loop when it reads
  // them from a struct.)
  template <bool EV>
  inline __attribute__((always_inline)) void
  stencil_row_body(int n, int K, const long *off, const int *cnt, const double *inv_r0,
                   const double *coef, const double *s0, const double *r0, size_t ncell_row,
                   const double *__restrict X, const double *__restrict Y,
                   const double *__restrict Z, double *__restrict FX, double *__restrict FY,
                   double *__restrict FZ, unsigned char *__restrict state, double *__restrict sx,
                   double *__restrict sy, double *__restrict sz, int *nbk, double *__restrict e0,
                   double *__restrict e1, double *__restrict e2, double *__restrict e3,
                   double *__restrict e4, double *__restrict e5, double *__restrict e6)
  {
    for (int q = 0; q < n; q++) sx[q] = sy[q] = sz[q] = 0.0;
    for (int k = 0; k < K; k++) {
      nbk[k] = 0;
      if (cnt[k] == 0) continue;
      const long o = off[k];
      const double ir0 = inv_r0[k], cv = coef[k], s0k = s0[k],
                   half_cr0 = EV ? 0.5 * cv * r0[k] : 0.0;
      const double *__restrict xj = X + o, *__restrict yj = Y + o, *__restrict zj = Z + o;
      double *__restrict fxj = FX + o, *__restrict fyj = FY + o, *__restrict fzj = FZ + o;
      unsigned char *__restrict st = state + (size_t) k * ncell_row;
      int nb = 0;
      for (int q = 0; q < n; q++) {
        const double dx = xj[q] - X[q], dy = yj[q] - Y[q], dz = zj[q] - Z[q];
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double s = r * ir0 - 1.0;
        const double z = r > 0.0 ? 0.0 : 1.0;
        const double inv_r = 1.0 / (r + z);
        const int intact = st[q];
        const int over = CriticalStretch::breaks(s, s0k) ? 1 : 0;
        const int gone = intact & over;
        nb += gone;
        st[q] = (unsigned char) (intact + gone);
        const double carries = (double) (intact - gone);
        const double fb = cv * s * inv_r * ((1.0 - z) * carries);
        const double tx = dx * fb, ty = dy * fb, tz = dz * fb;
        sx[q] += tx;
        sy[q] += ty;
        sz[q] += tz;
        fxj[q] -= tx;
        fyj[q] -= ty;
        fzj[q] -= tz;
        if (EV) {
          // (sums per node: a sum over q would not be vectorised without reassociation)
          e0[q] += half_cr0 * s * s * carries;
          e1[q] += dx * tx;
          e2[q] += dy * ty;
          e3[q] += dz * tz;
          e4[q] += dx * ty;
          e5[q] += dx * tz;
          e6[q] += dy * tz;
        }
      }
      nbk[k] = nb;
    }
  }

  PDFRAC_VECTOR_CLONES __attribute__((noinline)) void
  stencil_row(int n, int K, const long *off, const int *cnt, const double *inv_r0,
              const double *coef, const double *s0, size_t ncell_row, const double *__restrict X,
              const double *__restrict Y, const double *__restrict Z, double *__restrict FX,
              double *__restrict FY, double *__restrict FZ, unsigned char *__restrict state,
              double *__restrict sx, double *__restrict sy, double *__restrict sz, int *nbk)
  {
    stencil_row_body<false>(n, K, off, cnt, inv_r0, coef, s0, nullptr, ncell_row, X, Y, Z, FX, FY,
                            FZ, state, sx, sy, sz, nbk, nullptr, nullptr, nullptr, nullptr, nullptr,
                            nullptr, nullptr);
  }

  PDFRAC_VECTOR_CLONES __attribute__((noinline)) void
  stencil_row_ev(int n, int K, const long *off, const int *cnt, const double *inv_r0,
                 const double *coef, const double *s0, const double *r0, size_t ncell_row,
                 const double *__restrict X, const double *__restrict Y, const double *__restrict Z,
                 double *__restrict FX, double *__restrict FY, double *__restrict FZ,
                 unsigned char *__restrict state, double *__restrict sx, double *__restrict sy,
                 double *__restrict sz, int *nbk, double *__restrict ev)
  {
    stencil_row_body<true>(n, K, off, cnt, inv_r0, coef, s0, r0, ncell_row, X, Y, Z, FX, FY, FZ,
                           state, sx, sy, sz, nbk, ev, ev + n, ev + 2 * n, ev + 3 * n, ev + 4 * n,
                           ev + 5 * n, ev + 6 * n);
  }

#if defined(PDFRAC_CLONES_ACTIVE)
#define PDFRAC_STENCIL_AVX512
  // the same row in AVX-512 with 8 nodes of the row in registers over all offsets (their
  // positions and own forces); the partners' positions and forces and the bonds' states go
  // through memory. n is a multiple of 8 (rows are padded). The sums of energy and virial are
  // per vector lane (ev[m n + q] as stencil_row_ev). Fused multiply-adds round once where the
  // plain row rounds twice: the same bonds to round-off.
  template <bool EV>
  __attribute__((target("avx512f"), noinline)) void
  stencil_row_avx512(int n, int K, const long *off, const int *cnt, const double *inv_r0,
                     const double *coef, const double *s0, const double *r0, size_t ncell_row,
                     const double *X, const double *Y, const double *Z, double *FX, double *FY,
                     double *FZ, unsigned char *state, double *sx, double *sy, double *sz, int *nbk,
                     double *ev)
  {
    for (int k = 0; k < K; k++) nbk[k] = 0;
    const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
    for (int q0 = 0; q0 < n; q0 += 8) {
      const __m512d xi = _mm512_loadu_pd(X + q0), yi = _mm512_loadu_pd(Y + q0),
                    zi = _mm512_loadu_pd(Z + q0);
      __m512d ax = zero, ay = zero, az = zero;
      __m512d e0 = zero, e1 = zero, e2 = zero, e3 = zero, e4 = zero, e5 = zero, e6 = zero;
      for (int k = 0; k < K; k++) {
        if (cnt[k] == 0) continue;
        unsigned char *st = state + (size_t) k * ncell_row + q0;
        const __m512i st8 =
            _mm512_maskz_cvtepu8_epi64((__mmask8) 0xFF, _mm_loadl_epi64((const __m128i *) st));
        const __mmask8 intact = _mm512_test_epi64_mask(st8, st8);
        if (!intact) continue;
        const long o = q0 + off[k];
        const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(X + o), xi);
        const __m512d dy = _mm512_sub_pd(_mm512_loadu_pd(Y + o), yi);
        const __m512d dz = _mm512_sub_pd(_mm512_loadu_pd(Z + o), zi);
        const __m512d rsq = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        const __m512d r = _mm512_maskz_sqrt_pd((__mmask8) 0xFF, rsq);
        const __m512d s = _mm512_fmsub_pd(r, _mm512_set1_pd(inv_r0[k]), one);
        const __mmask8 over = _mm512_cmp_pd_mask(s, _mm512_set1_pd(s0[k]), _CMP_GT_OQ) & intact;
        const __mmask8 carries = intact & ~over;
        if (over) {
          nbk[k] += __builtin_popcount((unsigned) over);
          // 1: intact, 2: broke now, 0: none
          const __m512i now = _mm512_add_epi64(_mm512_maskz_mov_epi64(intact, _mm512_set1_epi64(1)),
                                               _mm512_maskz_mov_epi64(over, _mm512_set1_epi64(1)));
          _mm_storel_epi64((__m128i *) st, _mm512_maskz_cvtepi64_epi8((__mmask8) 0xFF, now));
        }
        const __mmask8 keep = carries & _mm512_cmp_pd_mask(r, zero, _CMP_GT_OQ);
        const __m512d cs = _mm512_mul_pd(_mm512_set1_pd(coef[k]), s);
        const __m512d fb = _mm512_maskz_div_pd(keep, cs, r);
        const __m512d tx = _mm512_mul_pd(dx, fb), ty = _mm512_mul_pd(dy, fb),
                      tz = _mm512_mul_pd(dz, fb);
        ax = _mm512_add_pd(ax, tx);
        ay = _mm512_add_pd(ay, ty);
        az = _mm512_add_pd(az, tz);
        _mm512_storeu_pd(FX + o, _mm512_sub_pd(_mm512_loadu_pd(FX + o), tx));
        _mm512_storeu_pd(FY + o, _mm512_sub_pd(_mm512_loadu_pd(FY + o), ty));
        _mm512_storeu_pd(FZ + o, _mm512_sub_pd(_mm512_loadu_pd(FZ + o), tz));
        if (EV) {
          const __m512d ss = _mm512_maskz_mul_pd(carries, s, s);
          e0 = _mm512_fmadd_pd(_mm512_set1_pd(0.5 * coef[k] * r0[k]), ss, e0);
          e1 = _mm512_fmadd_pd(dx, tx, e1);
          e2 = _mm512_fmadd_pd(dy, ty, e2);
          e3 = _mm512_fmadd_pd(dz, tz, e3);
          e4 = _mm512_fmadd_pd(dx, ty, e4);
          e5 = _mm512_fmadd_pd(dx, tz, e5);
          e6 = _mm512_fmadd_pd(dy, tz, e6);
        }
      }
      _mm512_storeu_pd(sx + q0, ax);
      _mm512_storeu_pd(sy + q0, ay);
      _mm512_storeu_pd(sz + q0, az);
      if (EV) {
        const __m512d e[7] = {e0, e1, e2, e3, e4, e5, e6};
        for (int m = 0; m < 7; m++) _mm512_storeu_pd(ev + (size_t) m * n + q0, e[m]);
      }
    }
  }

  bool cpu_has_avx512()
  {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f");
  }
#endif

}    // namespace

bool LatticeStencil::lattice_cells(int nlocal, int nall, const double *xref,
                                   const unsigned char *candidate, std::vector<long> &cellxyz,
                                   std::vector<unsigned char> &on, bool new_origin)
{
  if (new_origin) {
    int first = -1;
    for (int i = 0; i < nlocal && first < 0; i++)
      if (candidate[i]) first = i;
    if (first < 0) return false;
    for (int e = 0; e < 3; e++) origin[e] = xref[3 * (size_t) first + e];
  }
  cellxyz.assign(3 * (size_t) nall, 0);
  on.assign(nall, 0);
  bool any_local = false;
  for (int n = 0; n < nall; n++) {
    if (!candidate[n]) continue;
    bool fits = true;
    for (int e = 0; e < 3; e++) {
      const double t = (xref[3 * (size_t) n + e] - origin[e]) / a;
      const double c = std::floor(t + 0.5);
      fits = fits && std::fabs(t - c) <= 1.0e-6;
      cellxyz[3 * (size_t) n + e] = (long) c;
    }
    on[n] = fits ? 1 : 0;
    any_local = any_local || (fits && n < nlocal);
  }
  return any_local;
}

void LatticeStencil::make_grid(int nlocal, int nall, const std::vector<long> &cellxyz,
                               std::vector<unsigned char> &on)
{
  long hi[3] = {0, 0, 0};
  long nlattice = 0;
  bool first = true;
  for (int i = 0; i < nlocal; i++) {
    if (!on[i]) continue;
    nlattice++;
    for (int e = 0; e < 3; e++) {
      const long c = cellxyz[3 * (size_t) i + e];
      lo[e] = first ? c : std::min(lo[e], c);
      hi[e] = first ? c : std::max(hi[e], c);
    }
    first = false;
  }
  for (int e = 0; e < 3; e++) {
    lo[e] -= R;
    hi[e] += R;
  }
  // (rows are run in whole vectors of 8 nodes: up to 7 cells past a row's end, never bonded)
  hi[0] += kRowPad - 1;
  gx = hi[0] - lo[0] + 1;
  gy = hi[1] - lo[1] + 1;
  gz = hi[2] - lo[2] + 1;
  // a lattice this sparse (nodes far apart in one rank's share) is not worth a grid
  const double cells = (double) gx * (double) gy * (double) gz;
  if (cells > 64.0 * (double) nlattice + 65536.0) {
    gx = gy = gz = ncell = 0;
    return;
  }
  ncell = gx * gy * gz;
  place_nodes(nall, cellxyz, on);
  seg_of_cell.assign(ncell, -1);
  for (long c = 0; c < ncell; c++) {
    const int n = node_of[c];
    if (n < 0 || n >= nlocal) continue;
    if (!segments.empty() && segments.back().c0 + segments.back().n == c)
      segments.back().n++;
    else
      segments.push_back({c, 1, 0, 0});
    seg_of_cell[c] = (int) segments.size() - 1;
  }
}

void LatticeStencil::place_nodes(int nall, const std::vector<long> &cellxyz,
                                 std::vector<unsigned char> &on)
{
  node_of.assign(ncell, -1);
  node_cell.assign(nall, -1);
  occupied.clear();
  for (int n = 0; n < nall; n++) {
    if (!on[n]) continue;
    const long *c = &cellxyz[3 * (size_t) n];
    bool inside = true;
    for (int e = 0; e < 3; e++)
      inside = inside && c[e] >= lo[e] && c[e] < lo[e] + (e == 0 ? gx : (e == 1 ? gy : gz));
    if (!inside) {
      on[n] = 0;
      continue;
    }
    node_cell[n] = cell_of(c);
    int &slot = node_of[node_cell[n]];
    slot = slot == -1 ? n : -2;
  }
  // two nodes in one cell: neither is a lattice node
  for (int n = 0; n < nall; n++)
    if (node_cell[n] >= 0 && node_of[node_cell[n]] == -2) {
      on[n] = 0;
      node_cell[n] = -1;
    }
  for (long c = 0; c < ncell; c++)
    if (node_of[c] >= 0) occupied.emplace_back(c, node_of[c]);
}

size_t LatticeStencil::lay_out_segments()
{
  const size_t K = off.size();
  size_t nstate = 0;
  for (size_t g = 0; g < segments.size(); g++) {
    segments[g].state = nstate;
    segments[g].coef = g * K;
    nstate += (size_t) segments[g].stride() * K;
  }
  base.assign(segments.size() * K, kNoEntry);
  count.assign(segments.size() * K, 0);
  return nstate;
}

void LatticeStencil::drop_cell(const Segment &s, int q)
{
  const int K = (int) off.size();
  for (int k = 0; k < K; k++) {
    unsigned char &st = state[s.state + (size_t) k * s.stride() + q];
    if (!st) continue;
    st = 0;
    count[s.coef + k]--;
    nbond_total--;
  }
}

long LatticeStencil::bonds_to_vacated(const std::vector<std::pair<long, int>> &was_occupied) const
{
  long lost = 0;
  for (const auto &cn : was_occupied) {
    const long c = cn.first;
    if (node_of[c] >= 0) continue;
    for (size_t k = 0; k < off.size(); k++) {
      const long from = c - off[k];
      if (from < 0 || from >= ncell || seg_of_cell[from] < 0) continue;
      const Segment &s = segments[seg_of_cell[from]];
      if (state[s.state + k * (size_t) s.stride() + (from - s.c0)]) lost++;
    }
  }
  return lost;
}

bool LatticeStencil::forget(int i, int j)
{
  if (i < 0 || j < 0 || i >= (int) node_cell.size() || j >= (int) node_cell.size()) return false;
  const long ci = node_cell[i], cj = node_cell[j];
  if (ci < 0 || cj < 0 || seg_of_cell[ci] < 0) return false;
  const Segment &s = segments[seg_of_cell[ci]];
  const long o = cj - ci;
  for (size_t k = 0; k < off.size(); k++) {
    if (off[k] != o) continue;
    unsigned char &st = state[s.state + k * (size_t) s.stride() + (ci - s.c0)];
    if (!st) return false;
    st = 0;
    count[s.coef + k]--;
    nbond_total--;
    return true;
  }
  return false;
}

void LatticeStencil::finish_build(int /*nlocal*/)
{
  for (std::vector<double> *v : {&X, &Y, &Z, &FX, &FY, &FZ}) v->assign(ncell, 0.0);
  // empty cells: their lattice points (finite, apart), never bonded
  for (long c = 0; c < ncell; c++) {
    const long cx = c % gx, cy = (c / gx) % gy, cz = c / (gx * gy);
    X[c] = origin[0] + a * (double) (cx + lo[0]);
    Y[c] = origin[1] + a * (double) (cy + lo[1]);
    Z[c] = origin[2] + a * (double) (cz + lo[2]);
  }
  int nmax = 1;
  for (const Segment &s : segments) nmax = std::max(nmax, s.stride());
  for (std::vector<double> *v : {&rowx, &rowy, &rowz}) v->assign(nmax, 0.0);
  const size_t K = off.size();
  for (std::vector<double> *v : {&ir0, &cv, &s0k, &r0k}) v->assign(K, 0.0);
  nbk.assign(K, 0);
}

void LatticeStencil::load_coefficients(const Segment &s, const BondCoef *coefs, double volume)
{
  for (size_t k = 0; k < off.size(); k++) {
    if (count[s.coef + k] == 0) continue;
    const BondCoef &b = coefs[base[s.coef + k]];
    ir0[k] = b.inv_r0;
    cv[k] = b.coef * volume;
    s0k[k] = b.nofail ? BondChunk::kNever : b.s0;
    r0k[k] = b.r0;
  }
}

void LatticeStencil::run_kernel(const Segment &s, bool ev, double *evsum)
{
  const int K = (int) off.size(), n8 = s.stride();
  const long c0 = s.c0;
  if (ev) evrow.assign(7 * (size_t) n8, 0.0);
#if defined(PDFRAC_STENCIL_AVX512)
  static const bool avx512 = cpu_has_avx512();
  if (avx512 && !plain) {
    if (ev)
      stencil_row_avx512<true>(n8, K, off.data(), &count[s.coef], ir0.data(), cv.data(), s0k.data(),
                               r0k.data(), (size_t) n8, &X[c0], &Y[c0], &Z[c0], &FX[c0], &FY[c0],
                               &FZ[c0], &state[s.state], rowx.data(), rowy.data(), rowz.data(),
                               nbk.data(), evrow.data());
    else
      stencil_row_avx512<false>(n8, K, off.data(), &count[s.coef], ir0.data(), cv.data(),
                                s0k.data(), r0k.data(), (size_t) n8, &X[c0], &Y[c0], &Z[c0],
                                &FX[c0], &FY[c0], &FZ[c0], &state[s.state], rowx.data(),
                                rowy.data(), rowz.data(), nbk.data(), nullptr);
  } else
#endif
      if (ev)
    stencil_row_ev(n8, K, off.data(), &count[s.coef], ir0.data(), cv.data(), s0k.data(), r0k.data(),
                   (size_t) n8, &X[c0], &Y[c0], &Z[c0], &FX[c0], &FY[c0], &FZ[c0], &state[s.state],
                   rowx.data(), rowy.data(), rowz.data(), nbk.data(), evrow.data());
  else
    stencil_row(n8, K, off.data(), &count[s.coef], ir0.data(), cv.data(), s0k.data(), (size_t) n8,
                &X[c0], &Y[c0], &Z[c0], &FX[c0], &FY[c0], &FZ[c0], &state[s.state], rowx.data(),
                rowy.data(), rowz.data(), nbk.data());
  if (ev)
    for (int m = 0; m < 7; m++)
      for (int q = 0; q < s.n; q++) evsum[m] += evrow[(size_t) m * n8 + q];
}

void LatticeStencil::collect_breaks(const Segment &s, const BondCoef *coefs, double volume,
                                    StencilStep &step)
{
  for (size_t k = 0; k < off.size(); k++) {
    if (nbk[k] == 0) continue;
    count[s.coef + k] -= nbk[k];
    nbond_total -= nbk[k];
    step.nbreak += nbk[k];
    unsigned char *st = &state[s.state + k * (size_t) s.stride()];
    const BondCoef &b = coefs[base[s.coef + k]];
    for (int q = 0; q < s.n; q++) {
      if (st[q] != 2) continue;
      st[q] = 0;
      const long c = s.c0 + q, cj = c + off[k];
      step.broken.emplace_back(node_of[c], node_of[cj]);
      const double dx = X[cj] - X[c], dy = Y[cj] - Y[c], dz = Z[cj] - Z[c];
      const double sb = std::sqrt(dx * dx + dy * dy + dz * dz) * b.inv_r0 - 1.0;
      step.eng_broken += LinearBondForce::energy(b.coef, sb, b.r0) * volume * volume;
    }
  }
}

void LatticeStencil::run(const double *x, double *f, const BondCoef *coefs, double volume,
                         StencilStep &step, bool ev)
{
  if (segments.empty()) return;
  double evsum[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (const auto &o : occupied) {
    const double *xn = x + 3 * (size_t) o.second;
    X[o.first] = xn[0];
    Y[o.first] = xn[1];
    Z[o.first] = xn[2];
    FX[o.first] = FY[o.first] = FZ[o.first] = 0.0;
  }
  for (const Segment &s : segments) {
    load_coefficients(s, coefs, volume);
    run_kernel(s, ev, evsum);
    collect_breaks(s, coefs, volume, step);
    for (int q = 0; q < s.n; q++) {
      FX[s.c0 + q] += rowx[q];
      FY[s.c0 + q] += rowy[q];
      FZ[s.c0 + q] += rowz[q];
    }
  }
  for (const auto &o : occupied) {
    double *fn = f + 3 * (size_t) o.second;
    const double fx = FX[o.first], fy = FY[o.first], fz = FZ[o.first];
    fn[0] += fx;
    fn[1] += fy;
    fn[2] += fz;
    if (step.nonfinite < 0 && !std::isfinite(fx + fy + fz)) step.nonfinite = o.second;
  }
  // (the pair force of a bond is its force density times V_i V_j: the virial is -V times
  // the sums of d f with f the force density on the row's node)
  if (ev) {
    step.energy += evsum[0];
    for (int k = 0; k < 6; k++) step.virial[k] -= volume * evsum[k + 1];
  }
}

const char *LatticeStencil::kernel_name() const
{
#if defined(PDFRAC_STENCIL_AVX512)
  if (!plain && cpu_has_avx512()) return "AVX-512";
#endif
  return "vectorised by the compiler";
}

double LatticeStencil::bytes() const
{
  return (double) state.size() + 2.0 * (double) base.size() +
         4.0 * (double) (count.size() + node_of.size() + seg_of_cell.size()) +
         8.0 * (double) node_cell.size() + 8.0 * 6.0 * (double) ncell +
         16.0 * (double) occupied.size();
}

void LatticeStencil::clear()
{
  a = 0.0;
  R = 0;
  gx = gy = gz = ncell = 0;
  nbond_total = 0;
  node_of.clear();
  node_cell.clear();
  seg_of_cell.clear();
  occupied.clear();
  off.clear();
  offset_of.clear();
  segments.clear();
  state.clear();
  base.clear();
  count.clear();
}

}    // namespace pdfrac
