// PDFRAC bench/ideal: a standalone "ideal" bond loop, no LAMMPS around it.
//
// The problem of bench/block_bench.py: periodic 16^3 simple cubic block, a = 0.0005 m,
// delta = 3.0015 a, node volume a^3, density 2200, c = 1.6863e22, s00 = 0.05, alpha = 0,
// each bond stored once (61 bonds per node, 249856 bonds; on the node from which it points
// into the upper half space, or for unit-* as the package stores it, into the lower half
// space), the same displacement and velocity fields, dt = 1e-7 s,
// velocity-Verlet (fix nve) steps. Partial volumes: peri/pmb's rule (pd/bond "volume pmb",
// the rule of compat pmb), so the weights are those of the package's benchmark run.
//
// The same bond arithmetic is run with several data layouts:
//   unit-*  : the package's own bond loop, pdfrac::run_bond_loop of src/core/bond_loop.h
//             with its chunk kernels (src/core/bond_kernel.cpp) and damage laws, on the
//             storage the package gives it (rows of partners and uint16 geometry indices,
//             a table of BondCoef, x and f 3 per node, the partners' rows of four): the
//             package, standalone
//   pkg-*   : the package's old layout (rows of maxbond = 61 per node: int partner_local,
//             double r0, double weight, uint8 state; double** x and f with ghost atoms;
//             vfrac[j], type[j] and c0/s00/alpha[itype][jtype] per bond), written like
//             PairPDBond::eval() of src/pair_pd_bond.cpp
//   ideal-* : CSR, x and f padded to 4 doubles per node (one 32-byte slot), one coefficient
//             per bond k = c w V_i V_j (forces accumulated as forces, scaled by 1/V_i per
//             node at the end), 1/r0 per bond (s = r/r0 - 1), uint8 state, no type lookups
//   soa     : as ideal but x, y, z and fx, fy, fz in separate arrays
//   vec     : as ideal, inner loop branch-free (a broken bond gets k = 0, the state bits of
//             a row are set in a second, rare pass) and marked "#pragma GCC ivdep" (the
//             partners of one node are distinct), so that the compiler may vectorise it
//             (it does with -march=native -fno-math-errno: AVX-512 gathers/scatters)
//   split-* : the chunked loop in a layout of its own: 7 bytes per bond (int32 partner, uint16
//             index into a small table of {1/r0, c w V, s0}, uint8 state), CSR, x and f AoS4;
//             per node, chunks of up to 64 bonds: A gathers del and the table entry into a
//             pdfrac::BondChunk (scalar), B is the package's chunk kernel, C accumulates f_i
//             and scatters f_j (scalar). -c16/-c32 chunk sizes, -AC B trivial (timing only),
//             -B the kernel alone on L1-resident chunk arrays (timing only)
// and two laws:
//   def     : the package's default law (CriticalStretch): skip broken, s > s0 breaks the bond
//             before its force is added
//   pmb     : compat pmb (PmbCriticalStretch): force first, then break if
//             s > min(s0_i, s0_j); s0_new = max(s0_new, s00 - alpha s) on both nodes
//             (unit-pmb: as the package, PmbFrozenCriticalStretch on the steps where no node
//             s0 can change, alpha = 0 and no bond broke in the step before)
//   pmb-a0  : pmb with the alpha = 0 shortcut (s0_new of a node with an intact bond is s00:
//             no per-bond max, a per-node flag instead)
// Ghost atoms: only the images that bonds reach (x > box, y and z on both sides), refreshed
// from their owners every step; ghost forces are added back to the owners (reverse comm).
//
// Checks: all variants give the same forces as the first one run, unit-pmb unless --only
// leaves it out (max_i |f - f_ref| / max_i |f_ref| <= 1e-10), at the start and at the end;
// optionally that one and unit-* are compared with the LAMMPS dumps of bench/block_bench.py
// --keep too (pd-0.f0: deformed state; pd-0.f1: after N steps; --f0 FILE, --f1 FILE).
//
// Build (from the repository's top): g++ -O3 -fno-math-errno [-march=native] -std=c++11 -I src
//   -o ideal_loop bench/ideal/ideal_loop.cpp src/core/bond_kernel.cpp src/core/damage_law.cpp
// (-fno-math-errno is needed for the chunk kernels to vectorise: with errno, sqrt is a call)
// Usage: ideal_loop [-n STEPS] [-r REPEAT] [--f0 FILE] [--f1 FILE] [--only NAME[,NAME]]

#include "core/bond_loop.h"
#include "core/vector_clones.h"
#include "../standalone.h"

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>
#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace {

// ------------------------------------------------------------------ the problem
const int NC = 16;
const double A_LAT = 0.0005;
const double DELTA = 3.0015 * A_LAT;
const double DENSITY = 2200.0;
const double C_MICRO = 1.6863e22;
const double S00 = 0.05;
const double ALPHA = 0.0;
const double DT = 1.0e-7;
const double DISP_AMP = 2.0e-6;
const double VEL_AMP = 0.5;
const double PI = 3.14159265358979323846;

const unsigned char BROKEN = 1, NOFAIL = 2;

struct Problem {
  int n = 0, nlocal = 0, nghost = 0, nall = 0, maxbond = 0;
  double L = 0.0, V = 0.0;
  std::vector<double> x0, v0;    // 3 per local node: deformed positions, velocities
  std::vector<int> gsrc;         // owner of each ghost
  std::vector<double> gshift;    // 3 per ghost: image shift
  std::vector<int> start;        // CSR offsets, nlocal + 1
  std::vector<int> partner;      // local or ghost index
  std::vector<double> r0, w;     // reference length, partial-volume weight
  bool down = false;             // which end stores a bond (see build)
  long nbonds() const { return (long) partner.size(); }
};

// peri/pmb's partial-volume expression (same terms as src/core/partial_volume.h, rule PMB)
double pmb_weight(double r0, double delta, double dx)
{
  const double half = 0.5 * dx;
  if (std::fabs(r0 - delta) <= half)
    return (-1.0 / (2 * half)) * r0 + (1.0 + ((delta - half) / (2 * half)));
  return 1.0;
}

// down = false: each bond on the node from which it points into the upper half space, x
// first (the layouts of this file); true: into the lower half space, z first, as the
// package's FixPDFamily stores it (the same bonds; the partners behind their node in memory)
Problem build(int n, bool down)
{
  Problem p;
  p.n = n;
  p.down = down;
  p.nlocal = n * n * n;
  p.L = n * A_LAT;
  p.V = A_LAT * A_LAT * A_LAT;
  const double L = p.L;
  const double dx = std::cbrt(p.V);
  // reference positions (LAMMPS create_atoms order: x fastest, ID = 1 + index)
  std::vector<double> xr(3 * p.nlocal);
  for (int k = 0; k < n; k++)
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        const int id = i + n * (j + n * k);
        xr[3 * id] = i * A_LAT;
        xr[3 * id + 1] = j * A_LAT;
        xr[3 * id + 2] = k * A_LAT;
      }
  // the stored bond directions, |m|^2 a^2 <= delta^2
  std::vector<int> dirs;
  for (int mx = -3; mx <= 3; mx++)
    for (int my = -3; my <= 3; my++)
      for (int mz = -3; mz <= 3; mz++) {
        const bool keep = down ? mz < 0 || (mz == 0 && (my < 0 || (my == 0 && mx < 0)))
                               : mx > 0 || (mx == 0 && (my > 0 || (my == 0 && mz > 0)));
        if (!keep) continue;
        const double r = A_LAT * std::sqrt((double) (mx * mx + my * my + mz * mz));
        if (r * r > DELTA * DELTA) continue;
        dirs.push_back(mx);
        dirs.push_back(my);
        dirs.push_back(mz);
      }
  const int nd = (int) dirs.size() / 3;
  p.maxbond = nd;
  // ghosts: images that bonds reach, numbered in extended-grid order (z, y, x)
  std::map<long, int> ghost_of;    // key of the extended coordinate -> ghost slot
  auto key = [](int i, int j, int k) { return ((long) (k + 8) * 64 + (j + 8)) * 64 + (i + 8); };
  for (int id = 0; id < p.nlocal; id++) {
    const int i = id % n, j = (id / n) % n, k = id / (n * n);
    for (int d = 0; d < nd; d++) {
      const int pi = i + dirs[3 * d], pj = j + dirs[3 * d + 1], pk = k + dirs[3 * d + 2];
      if (pi >= 0 && pi < n && pj >= 0 && pj < n && pk >= 0 && pk < n) continue;
      ghost_of[key(pi, pj, pk)] = 0;
    }
  }
  p.nghost = (int) ghost_of.size();
  p.nall = p.nlocal + p.nghost;
  int g = 0;
  for (auto &e : ghost_of) {
    e.second = p.nlocal + g++;
    const long kk = e.first;
    const int pi = (int) (kk % 64) - 8, pj = (int) ((kk / 64) % 64) - 8, pk = (int) (kk / 4096) - 8;
    const int wi = (pi + n) % n, wj = (pj + n) % n, wk = (pk + n) % n;
    p.gsrc.push_back(wi + n * (wj + n * wk));
    p.gshift.push_back((double) ((pi - wi) / n) * L);
    p.gshift.push_back((double) ((pj - wj) / n) * L);
    p.gshift.push_back((double) ((pk - wk) / n) * L);
  }
  // bonds, CSR
  p.start.push_back(0);
  for (int id = 0; id < p.nlocal; id++) {
    const int i = id % n, j = (id / n) % n, k = id / (n * n);
    for (int d = 0; d < nd; d++) {
      const int pi = i + dirs[3 * d], pj = j + dirs[3 * d + 1], pk = k + dirs[3 * d + 2];
      int jj;
      if (pi >= 0 && pi < n && pj >= 0 && pj < n && pk >= 0 && pk < n)
        jj = pi + n * (pj + n * pk);
      else
        jj = ghost_of[key(pi, pj, pk)];
      // reference bond vector as the package sees it: x_j - x_i of the lattice positions
      double xj[3];
      if (jj < p.nlocal)
        for (int c = 0; c < 3; c++) xj[c] = xr[3 * jj + c];
      else
        for (int c = 0; c < 3; c++)
          xj[c] = xr[3 * p.gsrc[jj - p.nlocal] + c] + p.gshift[3 * (jj - p.nlocal) + c];
      const double e0 = xj[0] - xr[3 * id], e1 = xj[1] - xr[3 * id + 1],
                   e2 = xj[2] - xr[3 * id + 2];
      const double r = std::sqrt(e0 * e0 + e1 * e1 + e2 * e2);
      p.partner.push_back(jj);
      p.r0.push_back(r);
      p.w.push_back(pmb_weight(r, DELTA, dx));
    }
    p.start.push_back((int) p.partner.size());
  }
  // displacement and velocity fields of bench/block_bench.py. LAMMPS's displace_atoms moves
  // one component after the other (ux from the lattice position, uy from the position moved
  // along x, uz from the one moved along x and y); velocity set evaluates its fields at the
  // displaced positions
  p.x0.resize(3 * p.nlocal);
  p.v0.resize(3 * p.nlocal);
  for (int id = 0; id < p.nlocal; id++) {
    double x = xr[3 * id], y = xr[3 * id + 1], z = xr[3 * id + 2];
    x += DISP_AMP * (std::sin(2 * PI * y / L) + 0.5 * std::cos(2 * PI * (x + z) / L));
    y += DISP_AMP *
         (std::sin(2 * PI * z / L) * std::cos(2 * PI * x / L) + 0.3 * std::sin(4 * PI * y / L));
    z += DISP_AMP * (std::sin(2 * PI * x / L) + 0.4 * std::cos(2 * PI * (y - z) / L));
    p.x0[3 * id] = x;
    p.x0[3 * id + 1] = y;
    p.x0[3 * id + 2] = z;
    p.v0[3 * id] = VEL_AMP * std::sin(2 * PI * z / L);
    p.v0[3 * id + 1] = VEL_AMP * std::cos(2 * PI * x / L);
    p.v0[3 * id + 2] = VEL_AMP * std::sin(2 * PI * (x + y) / L);
  }
  return p;
}

enum Law { DEF, PMB, PMB_A0 };
const char *law_name(Law l)
{
  return l == DEF ? "def" : (l == PMB ? "pmb" : "pmb-a0");
}

using pdfrac_bench::Clock;
using pdfrac_bench::secs;

// fastest bond loop of one step in the current run (reset by each run_*)
double g_tmin = 1e300;
inline void add_time(double &tf, Clock::time_point t0)
{
  const double dt = secs(t0, Clock::now());
  tf += dt;
  g_tmin = std::min(g_tmin, dt);
}

struct Result {
  std::string name;
  double t_step = 0.0, t_force = 0.0;     // totals over the timed steps
  double t_force_min = 0.0;               // fastest single step's bond loop (robust to a
                                          // shared machine: most steps are not preempted)
  std::vector<double> f_first, f_last;    // 3 per local node, force densities
  long broken = 0;
};

// ================================================================== package layout
template <class T> T **create2d(int n1, int n2)
{
  T *data = (T *) calloc((size_t) n1 * n2, sizeof(T));
  T **rows = (T **) malloc(sizeof(T *) * n1);
  for (int i = 0; i < n1; i++) rows[i] = data + (size_t) i * n2;
  return rows;
}
template <class T> void destroy2d(T **a)
{
  if (a) {
    free(a[0]);
    free(a);
  }
}

struct PkgData {
  int nlocal, nall, ntypes = 1;
  double **x, **v, **f, **c0, **s00, **alpha;
  double *vfrac, *rmass, *s0, *s0_new;
  int *type, *nbond;
  int **plocal;
  double **r0, **weight;
  unsigned char **state;
  const Problem *p;
};

// like PairPDBond::eval<3, Law, 0>() for the laws CriticalStretch and PmbCriticalStretch
template <Law LAW> __attribute__((noinline)) void pkg_eval(PkgData &d, bool may_break_pmb)
{
  double **x = d.x;
  double **f = d.f;
  const double *vfrac = d.vfrac;
  const double *s0node = d.s0;
  const int *type = d.type;
  const int nlocal = d.nlocal;
  const int *nbond = d.nbond;
  int **plocal = d.plocal;
  double **r0 = d.r0;
  double **weight = d.weight;
  unsigned char **state = d.state;
  double *s0_new = d.s0_new;
  const bool before = LAW == DEF;

  for (int i = 0; i < nlocal; i++) {
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double vi = vfrac[i];
    const int itype = type[i];
    const double *ci = d.c0[itype];
    const double *s0i = d.s00[itype];
    const int *pj = plocal[i];
    const double *r0i = r0[i];
    const double *wi = weight[i];
    unsigned char *sti = state[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (int b = 0; b < nbond[i]; b++) {
      if (sti[b] & BROKEN) continue;
      const int j = pj[b];
      const int jtype = type[j];
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double r = sqrt(rsq);
      double dr = r - r0i[b];
      if (!before && fabs(dr) < 2.2204e-016) dr = 0.0;
      const double s = dr / r0i[b];
      if (before) {
        if (s > s0i[jtype] && !(sti[b] & NOFAIL)) {
          sti[b] |= BROKEN;
          continue;
        }
      }
      const double cws = ci[jtype] * wi[b] * s;
      const double fbond = r > 0.0 ? -cws / r : 0.0;
      const double fj = fbond * vfrac[j];
      fxi += delx * fj;
      fyi += dely * fj;
      fzi += delz * fj;
      f[j][0] -= delx * fbond * vi;
      f[j][1] -= dely * fbond * vi;
      f[j][2] -= delz * fbond * vi;
      if (!before) {
        if (may_break_pmb && s > std::min(s0node[i], s0node[j]) && !(sti[b] & NOFAIL))
          sti[b] |= BROKEN;
        const double cand = s0i[jtype] - d.alpha[itype][jtype] * s;
        s0_new[i] = std::max(s0_new[i], cand);
        s0_new[j] = std::max(s0_new[j], cand);
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    if (!std::isfinite(fxi + fyi + fzi)) {
      fprintf(stderr, "non-finite force on node %d\n", i);
      exit(2);
    }
  }
}

PkgData pkg_setup(const Problem &p)
{
  PkgData d;
  d.p = &p;
  d.nlocal = p.nlocal;
  d.nall = p.nall;
  d.x = create2d<double>(p.nall, 3);
  d.v = create2d<double>(p.nlocal, 3);
  d.f = create2d<double>(p.nall, 3);
  d.c0 = create2d<double>(2, 2);
  d.s00 = create2d<double>(2, 2);
  d.alpha = create2d<double>(2, 2);
  d.c0[1][1] = C_MICRO;
  d.s00[1][1] = S00;
  d.alpha[1][1] = ALPHA;
  d.vfrac = new double[p.nall];
  d.rmass = new double[p.nall];
  d.s0 = new double[p.nall];
  d.s0_new = new double[p.nall];
  d.type = new int[p.nall];
  d.nbond = new int[p.nlocal];
  d.plocal = create2d<int>(p.nlocal, p.maxbond);
  d.r0 = create2d<double>(p.nlocal, p.maxbond);
  d.weight = create2d<double>(p.nlocal, p.maxbond);
  d.state = create2d<unsigned char>(p.nlocal, p.maxbond);
  for (int i = 0; i < p.nall; i++) {
    d.vfrac[i] = p.V;
    d.rmass[i] = DENSITY;
    d.type[i] = 1;
    d.s0[i] = S00;    // s0 of the previous step: s00 - alpha s_min = s00 (alpha = 0)
  }
  for (int i = 0; i < p.nlocal; i++) {
    for (int c = 0; c < 3; c++) {
      d.x[i][c] = p.x0[3 * i + c];
      d.v[i][c] = p.v0[3 * i + c];
    }
    d.nbond[i] = p.start[i + 1] - p.start[i];
    for (int b = 0; b < d.nbond[i]; b++) {
      const int q = p.start[i] + b;
      d.plocal[i][b] = p.partner[q];
      d.r0[i][b] = p.r0[q];
      d.weight[i][b] = p.w[q];
      d.state[i][b] = 0;
    }
  }
  return d;
}

void pkg_free(PkgData &d)
{
  destroy2d(d.x);
  destroy2d(d.v);
  destroy2d(d.f);
  destroy2d(d.c0);
  destroy2d(d.s00);
  destroy2d(d.alpha);
  delete[] d.vfrac;
  delete[] d.rmass;
  delete[] d.s0;
  delete[] d.s0_new;
  delete[] d.type;
  delete[] d.nbond;
  destroy2d(d.plocal);
  destroy2d(d.r0);
  destroy2d(d.weight);
  destroy2d(d.state);
}

// forward comm (ghost x, s0), zero f, bond loop, reverse comm (f, s0_new)
template <Law LAW> void pkg_force(PkgData &d, bool may_break, double &tf)
{
  const Problem &p = *d.p;
  for (int g = 0; g < p.nghost; g++) {
    const int s = p.gsrc[g], gi = p.nlocal + g;
    for (int c = 0; c < 3; c++) d.x[gi][c] = d.x[s][c] + p.gshift[3 * g + c];
    d.s0[gi] = d.s0[s];
  }
  for (int i = 0; i < d.nall; i++) d.f[i][0] = d.f[i][1] = d.f[i][2] = 0.0;
  if (LAW != DEF)
    for (int i = 0; i < d.nall; i++) d.s0_new[i] = -1.0e300;
  auto t0 = Clock::now();
  pkg_eval<LAW>(d, may_break);
  add_time(tf, t0);
  for (int g = 0; g < p.nghost; g++) {
    const int s = p.gsrc[g], gi = p.nlocal + g;
    for (int c = 0; c < 3; c++) d.f[s][c] += d.f[gi][c];
    if (LAW != DEF) d.s0_new[s] = std::max(d.s0_new[s], d.s0_new[gi]);
  }
  if (LAW != DEF)
    for (int i = 0; i < d.nlocal; i++) d.s0[i] = d.s0_new[i] == -1.0e300 ? 1.0e300 : d.s0_new[i];
}

template <Law LAW> Result run_pkg(const Problem &p, int steps)
{
  Result res;
  res.name = std::string("pkg-") + law_name(LAW);
  PkgData d = pkg_setup(p);
  double tf = 0.0;
  pkg_force<LAW>(d, true, tf);
  res.f_first.assign(d.f[0], d.f[0] + 3 * p.nlocal);
  tf = 0.0;
  g_tmin = 1e300;
  const double dtf = 0.5 * DT;
  auto t0 = Clock::now();
  for (int st = 0; st < steps; st++) {
    for (int i = 0; i < d.nlocal; i++) {
      const double dtfm = dtf / d.rmass[i];
      for (int c = 0; c < 3; c++) {
        d.v[i][c] += dtfm * d.f[i][c];
        d.x[i][c] += DT * d.v[i][c];
      }
    }
    pkg_force<LAW>(d, true, tf);
    for (int i = 0; i < d.nlocal; i++) {
      const double dtfm = dtf / d.rmass[i];
      for (int c = 0; c < 3; c++) d.v[i][c] += dtfm * d.f[i][c];
    }
  }
  res.t_step = secs(t0, Clock::now());
  res.t_force = tf;
  res.t_force_min = g_tmin;
  res.f_last.assign(d.f[0], d.f[0] + 3 * p.nlocal);
  for (int i = 0; i < d.nlocal; i++)
    for (int b = 0; b < d.nbond[i]; b++) res.broken += d.state[i][b] & BROKEN;
  pkg_free(d);
  return res;
}

// ================================================================== ideal layouts
using pdfrac_bench::aligned;

struct IdealData {
  int nlocal, nall;
  long nb;
  double *x;        // 4 per node (x, y, z, pad)
  double *f;        // 4 per node, forces (not densities) during the loop
  double *xs[3];    // SoA variant
  double *fs[3];
  double *v;     // 4 per local node
  double *s0;    // pmb: node critical stretch of the previous step
  double *s0_new;
  unsigned char *has_intact;    // pmb-a0
  int *start;
  int *partner;
  double *inv_r0;
  double *kb;    // c w V_i V_j
  unsigned char *state;
  double inv_v;    // 1 / V_i (uniform here; an array in general)
  // for the ablations mix-*: the package's arithmetic in the ideal layout
  double *r0, *w, *vfrac;
  int *type;
  double c0[2][2];
  const Problem *p;
};

IdealData ideal_setup(const Problem &p)
{
  IdealData d;
  d.p = &p;
  d.nlocal = p.nlocal;
  d.nall = p.nall;
  d.nb = p.nbonds();
  d.x = aligned<double>(4 * (size_t) p.nall);
  d.f = aligned<double>(4 * (size_t) p.nall);
  for (int c = 0; c < 3; c++) {
    d.xs[c] = aligned<double>(p.nall);
    d.fs[c] = aligned<double>(p.nall);
  }
  d.v = aligned<double>(4 * (size_t) p.nlocal);
  d.s0 = aligned<double>(p.nall);
  d.s0_new = aligned<double>(p.nall);
  d.has_intact = aligned<unsigned char>(p.nall);
  d.start = aligned<int>(p.nlocal + 1);
  d.partner = aligned<int>(d.nb);
  d.inv_r0 = aligned<double>(d.nb);
  d.kb = aligned<double>(d.nb);
  d.state = aligned<unsigned char>(d.nb);
  d.inv_v = 1.0 / p.V;
  d.r0 = aligned<double>(d.nb);
  d.w = aligned<double>(d.nb);
  d.vfrac = aligned<double>(p.nall);
  d.type = aligned<int>(p.nall);
  d.c0[1][1] = C_MICRO;
  d.c0[0][0] = d.c0[0][1] = d.c0[1][0] = 0.0;
  for (int i = 0; i < p.nall; i++) {
    d.vfrac[i] = p.V;
    d.type[i] = 1;
  }
  for (int i = 0; i <= p.nlocal; i++) d.start[i] = p.start[i];
  for (long q = 0; q < d.nb; q++) {
    d.partner[q] = p.partner[q];
    d.inv_r0[q] = 1.0 / p.r0[q];
    d.kb[q] = C_MICRO * p.w[q] * p.V * p.V;
    d.state[q] = 0;
    d.r0[q] = p.r0[q];
    d.w[q] = p.w[q];
  }
  for (int i = 0; i < p.nall; i++) d.s0[i] = S00;
  for (int i = 0; i < p.nlocal; i++)
    for (int c = 0; c < 3; c++) {
      d.x[4 * i + c] = p.x0[3 * i + c];
      d.xs[c][i] = p.x0[3 * i + c];
      d.v[4 * i + c] = p.v0[3 * i + c];
    }
  return d;
}

void ideal_free(IdealData &d)
{
  free(d.x);
  free(d.f);
  for (int c = 0; c < 3; c++) {
    free(d.xs[c]);
    free(d.fs[c]);
  }
  free(d.v);
  free(d.s0);
  free(d.s0_new);
  free(d.has_intact);
  free(d.start);
  free(d.partner);
  free(d.inv_r0);
  free(d.kb);
  free(d.state);
  free(d.r0);
  free(d.w);
  free(d.vfrac);
  free(d.type);
}

enum Layout { AOS, SOA, VEC, AVX512, RSQ, MIX1 = 17, MIX2 = 18, MIX3 = 19 };

// ablations (default law, ideal layout: CSR, AoS4, restrict): MIX1 = the package's
// s = (r - r0) / r0 (two divisions per bond, r0 stored), MIX2 = the package's coefficient
// c0[type_i][type_j] w_b and vfrac[j], vfrac[i] per bond (force densities directly),
// MIX3 = both: the package's arithmetic in the ideal layout
template <int OPT> __attribute__((noinline)) void ideal_eval_mix(IdealData &d)
{
  const double *__restrict x = d.x;
  double *__restrict f = d.f;
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const double *__restrict ir0 = d.inv_r0;
  const double *__restrict r0 = d.r0;
  const double *__restrict kb = d.kb;
  const double *__restrict w = d.w;
  const double *__restrict vfrac = d.vfrac;
  const int *__restrict type = d.type;
  unsigned char *__restrict st = d.state;
  for (int i = 0; i < d.nlocal; i++) {
    const double xi = x[4 * i], yi = x[4 * i + 1], zi = x[4 * i + 2];
    const double vi = vfrac[i];
    const double *ci = d.c0[type[i]];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (int b = start[i]; b < start[i + 1]; b++) {
      if (st[b] & BROKEN) continue;
      const int j = pj[b];
      const double dx = xi - x[4 * j], dy = yi - x[4 * j + 1], dz = zi - x[4 * j + 2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double s = (OPT & 1) ? (r - r0[b]) / r0[b] : r * ir0[b] - 1.0;
      if (s > S00 && !(st[b] & NOFAIL)) {
        st[b] |= BROKEN;
        continue;
      }
      if (OPT & 2) {
        const double fb = -(ci[type[j]] * w[b] * s) / r;
        const double fj = fb * vfrac[j];
        fxi += dx * fj;
        fyi += dy * fj;
        fzi += dz * fj;
        f[4 * j] -= dx * fb * vi;
        f[4 * j + 1] -= dy * fb * vi;
        f[4 * j + 2] -= dz * fb * vi;
      } else {
        const double fb = -kb[b] * s / r;
        fxi += dx * fb;
        fyi += dy * fb;
        fzi += dz * fb;
        f[4 * j] -= dx * fb;
        f[4 * j + 1] -= dy * fb;
        f[4 * j + 2] -= dz * fb;
      }
    }
    f[4 * i] += fxi;
    f[4 * i + 1] += fyi;
    f[4 * i + 2] += fzi;
  }
}

template <Law LAW> __attribute__((noinline)) void ideal_eval_aos(IdealData &d)
{
  const double *__restrict x = d.x;
  double *__restrict f = d.f;
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const double *__restrict ir0 = d.inv_r0;
  const double *__restrict kb = d.kb;
  unsigned char *__restrict st = d.state;
  const double *__restrict s0 = d.s0;
  double *__restrict s0n = d.s0_new;
  unsigned char *__restrict hi = d.has_intact;
  for (int i = 0; i < d.nlocal; i++) {
    const double xi = x[4 * i], yi = x[4 * i + 1], zi = x[4 * i + 2];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    double s0ni = -1.0e300;
    const double s0i = LAW == PMB ? s0[i] : 0.0;
    unsigned char anyi = 0;
    for (int b = start[i]; b < start[i + 1]; b++) {
      if (st[b] & BROKEN) continue;
      const int j = pj[b];
      const double dx = xi - x[4 * j], dy = yi - x[4 * j + 1], dz = zi - x[4 * j + 2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double s = r * ir0[b] - 1.0;
      if (LAW == DEF && s > S00 && !(st[b] & NOFAIL)) {
        st[b] |= BROKEN;
        continue;
      }
      const double fb = -kb[b] * s / r;
      fxi += dx * fb;
      fyi += dy * fb;
      fzi += dz * fb;
      f[4 * j] -= dx * fb;
      f[4 * j + 1] -= dy * fb;
      f[4 * j + 2] -= dz * fb;
      if (LAW == PMB) {
        if (s > std::min(s0i, s0[j]) && !(st[b] & NOFAIL)) st[b] |= BROKEN;
        const double cand = S00 - ALPHA * s;
        s0ni = std::max(s0ni, cand);
        s0n[j] = std::max(s0n[j], cand);
      } else if (LAW == PMB_A0) {
        // alpha = 0: every node with an intact bond gets s0 = s00
        if (s > S00 && !(st[b] & NOFAIL)) st[b] |= BROKEN;
        anyi = 1;
        hi[j] = 1;
      }
    }
    f[4 * i] += fxi;
    f[4 * i + 1] += fyi;
    f[4 * i + 2] += fzi;
    if (LAW == PMB) s0n[i] = std::max(s0n[i], s0ni);
    if (LAW == PMB_A0) hi[i] |= anyi;
  }
}

template <Law LAW> __attribute__((noinline)) void ideal_eval_soa(IdealData &d)
{
  const double *__restrict X = d.xs[0];
  const double *__restrict Y = d.xs[1];
  const double *__restrict Z = d.xs[2];
  double *__restrict FX = d.fs[0];
  double *__restrict FY = d.fs[1];
  double *__restrict FZ = d.fs[2];
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const double *__restrict ir0 = d.inv_r0;
  const double *__restrict kb = d.kb;
  unsigned char *__restrict st = d.state;
  for (int i = 0; i < d.nlocal; i++) {
    const double xi = X[i], yi = Y[i], zi = Z[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (int b = start[i]; b < start[i + 1]; b++) {
      if (st[b] & BROKEN) continue;
      const int j = pj[b];
      const double dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double s = r * ir0[b] - 1.0;
      if (s > S00 && !(st[b] & NOFAIL)) {
        st[b] |= BROKEN;
        continue;
      }
      const double fb = -kb[b] * s / r;
      fxi += dx * fb;
      fyi += dy * fb;
      fzi += dz * fb;
      FX[j] -= dx * fb;
      FY[j] -= dy * fb;
      FZ[j] -= dz * fb;
    }
    FX[i] += fxi;
    FY[i] += fyi;
    FZ[i] += fzi;
  }
}

// branch-free inner loop: a broken bond contributes 0 (k masked); the state bits of a row
// in which a bond broke are set in a second pass (rare); partners of one node are distinct,
// so the scatter to f[j] has no conflicts
template <Law LAW> __attribute__((noinline)) void ideal_eval_vec(IdealData &d)
{
  const double *__restrict x = d.x;
  double *__restrict f = d.f;
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const double *__restrict ir0 = d.inv_r0;
  const double *__restrict kb = d.kb;
  unsigned char *__restrict st = d.state;
  for (int i = 0; i < d.nlocal; i++) {
    const double xi = x[4 * i], yi = x[4 * i + 1], zi = x[4 * i + 2];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    const int b0 = start[i], b1 = start[i + 1];
    int nbrk = 0;
#pragma GCC ivdep
    for (int b = b0; b < b1; b++) {
      const int j = pj[b];
      const double dx = xi - x[4 * j], dy = yi - x[4 * j + 1], dz = zi - x[4 * j + 2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double s = r * ir0[b] - 1.0;
      const int sb = st[b];
      const int brk = (s > S00) & ((sb & NOFAIL) == 0) & ((sb & BROKEN) == 0);
      nbrk += brk;
      const double k = ((sb & BROKEN) | brk) ? 0.0 : kb[b];
      const double fb = -k * s / r;
      fxi += dx * fb;
      fyi += dy * fb;
      fzi += dz * fb;
      f[4 * j] -= dx * fb;
      f[4 * j + 1] -= dy * fb;
      f[4 * j + 2] -= dz * fb;
    }
    // rare: a bond of this row broke in this step; set its state bit (same test)
    if (nbrk)
      for (int b = b0; b < b1; b++) {
        const int j = pj[b];
        const double dx = xi - x[4 * j], dy = yi - x[4 * j + 1], dz = zi - x[4 * j + 2];
        const double s = std::sqrt(dx * dx + dy * dy + dz * dz) * ir0[b] - 1.0;
        if (s > S00 && !(st[b] & NOFAIL)) st[b] |= BROKEN;
      }
    f[4 * i] += fxi;
    f[4 * i + 1] += fyi;
    f[4 * i + 2] += fzi;
  }
}

#ifdef __AVX512F__
// the ideal loop without sqrt and division: 1/r from the AVX-512 14-bit estimate
// vrsqrt14sd and two Newton steps (relative error ~1e-16), r = r^2 (1/r), s = r/r0 - 1,
// f = -k s (1/r): only multiplications and FMAs per bond
__attribute__((noinline)) void ideal_eval_rsqrt(IdealData &d)
{
  const double *__restrict x = d.x;
  double *__restrict f = d.f;
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const double *__restrict ir0 = d.inv_r0;
  const double *__restrict kb = d.kb;
  unsigned char *__restrict st = d.state;
  for (int i = 0; i < d.nlocal; i++) {
    const double xi = x[4 * i], yi = x[4 * i + 1], zi = x[4 * i + 2];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (int b = start[i]; b < start[i + 1]; b++) {
      if (st[b] & BROKEN) continue;
      const int j = pj[b];
      const double dx = xi - x[4 * j], dy = yi - x[4 * j + 1], dz = zi - x[4 * j + 2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const __m128d v = _mm_set_sd(rsq);
      double y = _mm_cvtsd_f64(_mm_rsqrt14_sd(v, v));
      const double h = 0.5 * rsq;
      y = y * (1.5 - h * y * y);
      y = y * (1.5 - h * y * y);
      const double s = rsq * y * ir0[b] - 1.0;
      if (s > S00 && !(st[b] & NOFAIL)) {
        st[b] |= BROKEN;
        continue;
      }
      const double fb = -kb[b] * s * y;
      fxi += dx * fb;
      fyi += dy * fb;
      fzi += dz * fb;
      f[4 * j] -= dx * fb;
      f[4 * j + 1] -= dy * fb;
      f[4 * j + 2] -= dz * fb;
    }
    f[4 * i] += fxi;
    f[4 * i + 1] += fyi;
    f[4 * i + 2] += fzi;
  }
}

// hand-written AVX-512 version of the ideal loop (default law): 8 bonds per vector, gathers
// of x[j], gather-subtract-scatter of f[j] (no conflicts: the partners of a node are distinct)
__attribute__((noinline)) void ideal_eval_avx512(IdealData &d)
{
  const double *__restrict x = d.x;
  double *__restrict f = d.f;
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const double *__restrict ir0 = d.inv_r0;
  const double *__restrict kb = d.kb;
  unsigned char *__restrict st = d.state;
  const __m512d one = _mm512_set1_pd(1.0), s00 = _mm512_set1_pd(S00);
  const __m256i bad = _mm256_set1_epi32(BROKEN | NOFAIL), brkbit = _mm256_set1_epi32(BROKEN);
  for (int i = 0; i < d.nlocal; i++) {
    const __m512d xi = _mm512_set1_pd(x[4 * i]), yi = _mm512_set1_pd(x[4 * i + 1]),
                  zi = _mm512_set1_pd(x[4 * i + 2]);
    __m512d fxi = _mm512_setzero_pd(), fyi = fxi, fzi = fxi;
    const int b1 = start[i + 1];
    for (int b = start[i]; b < b1; b += 8) {
      const int m = b1 - b < 8 ? b1 - b : 8;
      const __mmask8 k = (__mmask8) ((1u << m) - 1u);
      const __m256i j4 = _mm256_slli_epi32(_mm256_maskz_loadu_epi32(k, pj + b), 2);
      const __m512d xj = _mm512_mask_i32gather_pd(xi, k, j4, x, 8);
      const __m512d yj = _mm512_mask_i32gather_pd(yi, k, j4, x + 1, 8);
      const __m512d zj = _mm512_mask_i32gather_pd(zi, k, j4, x + 2, 8);
      const __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj),
                    dz = _mm512_sub_pd(zi, zj);
      const __m512d rsq = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
      const __m512d r = _mm512_sqrt_pd(rsq);
      const __m512d s = _mm512_fmsub_pd(r, _mm512_maskz_loadu_pd(k, ir0 + b), one);
      const __m256i sb = _mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(k, st + b));
      const __mmask8 broken = _mm256_test_epi32_mask(sb, brkbit);
      const __mmask8 mayb = _mm256_mask_testn_epi32_mask(k, sb, bad);    // intact, may fail
      const __mmask8 brk = _mm512_mask_cmp_pd_mask(mayb, s, s00, _CMP_GT_OQ);
      const __mmask8 alive = k & ~broken & ~brk;
      const __m512d fb =
          _mm512_maskz_div_pd(alive, _mm512_mul_pd(_mm512_maskz_loadu_pd(k, kb + b), s), r);
      // fb = +k s / r here: f_i -= del fb, f_j += del fb
      fxi = _mm512_fnmadd_pd(dx, fb, fxi);
      fyi = _mm512_fnmadd_pd(dy, fb, fyi);
      fzi = _mm512_fnmadd_pd(dz, fb, fzi);
      const __m512d z = _mm512_setzero_pd();
      __m512d g = _mm512_mask_i32gather_pd(z, alive, j4, f, 8);
      _mm512_mask_i32scatter_pd(f, alive, j4, _mm512_fmadd_pd(dx, fb, g), 8);
      g = _mm512_mask_i32gather_pd(z, alive, j4, f + 1, 8);
      _mm512_mask_i32scatter_pd(f + 1, alive, j4, _mm512_fmadd_pd(dy, fb, g), 8);
      g = _mm512_mask_i32gather_pd(z, alive, j4, f + 2, 8);
      _mm512_mask_i32scatter_pd(f + 2, alive, j4, _mm512_fmadd_pd(dz, fb, g), 8);
      if (brk)
        for (int l = 0; l < m; l++)
          if (brk & (1u << l)) st[b + l] |= BROKEN;
    }
    f[4 * i] += _mm512_reduce_add_pd(fxi);
    f[4 * i + 1] += _mm512_reduce_add_pd(fyi);
    f[4 * i + 2] += _mm512_reduce_add_pd(fzi);
  }
}
#endif

template <Layout LAY, Law LAW> void ideal_force(IdealData &d, double &tf)
{
  const Problem &p = *d.p;
  const int nl = d.nlocal;
  if (LAY == SOA) {
    for (int g = 0; g < p.nghost; g++) {
      const int s = p.gsrc[g];
      for (int c = 0; c < 3; c++) d.xs[c][nl + g] = d.xs[c][s] + p.gshift[3 * g + c];
    }
    for (int c = 0; c < 3; c++) memset(d.fs[c], 0, sizeof(double) * d.nall);
  } else {
    for (int g = 0; g < p.nghost; g++) {
      const int s = p.gsrc[g];
      for (int c = 0; c < 3; c++) d.x[4 * (nl + g) + c] = d.x[4 * s + c] + p.gshift[3 * g + c];
    }
    memset(d.f, 0, sizeof(double) * 4 * d.nall);
  }
  if (LAW == PMB) {
    for (int g = 0; g < p.nghost; g++) d.s0[nl + g] = d.s0[p.gsrc[g]];
    for (int i = 0; i < d.nall; i++) d.s0_new[i] = -1.0e300;
  }
  if (LAW == PMB_A0) memset(d.has_intact, 0, d.nall);
  auto t0 = Clock::now();
  if (LAY == AOS) ideal_eval_aos<LAW>(d);
  if (LAY == SOA) ideal_eval_soa<LAW>(d);
  if (LAY == VEC) ideal_eval_vec<LAW>(d);
  if (LAY == MIX1) ideal_eval_mix<1>(d);
  if (LAY == MIX2) ideal_eval_mix<2>(d);
  if (LAY == MIX3) ideal_eval_mix<3>(d);
#ifdef __AVX512F__
  if (LAY == AVX512) ideal_eval_avx512(d);
  if (LAY == RSQ) ideal_eval_rsqrt(d);
#endif
  add_time(tf, t0);
  // reverse comm, then force -> force density (MIX2, MIX3: already densities)
  const double iv = (LAY == MIX2 || LAY == MIX3) ? 1.0 : d.inv_v;
  if (LAY == SOA) {
    for (int g = 0; g < p.nghost; g++)
      for (int c = 0; c < 3; c++) d.fs[c][p.gsrc[g]] += d.fs[c][nl + g];
    for (int c = 0; c < 3; c++)
      for (int i = 0; i < nl; i++) d.fs[c][i] *= iv;
  } else {
    for (int g = 0; g < p.nghost; g++)
      for (int c = 0; c < 3; c++) d.f[4 * p.gsrc[g] + c] += d.f[4 * (nl + g) + c];
    for (int i = 0; i < 4 * nl; i++) d.f[i] *= iv;
  }
  if (LAW == PMB) {
    for (int g = 0; g < p.nghost; g++)
      d.s0_new[p.gsrc[g]] = std::max(d.s0_new[p.gsrc[g]], d.s0_new[nl + g]);
    for (int i = 0; i < nl; i++) d.s0[i] = d.s0_new[i] == -1.0e300 ? 1.0e300 : d.s0_new[i];
  }
  if (LAW == PMB_A0) {
    for (int g = 0; g < p.nghost; g++) d.has_intact[p.gsrc[g]] |= d.has_intact[nl + g];
    // node s0 = s00 if it has an intact bond (only read by the pmb law; kept for parity)
    for (int i = 0; i < nl; i++) d.s0[i] = d.has_intact[i] ? S00 : 1.0e300;
  }
}

template <Layout LAY> void copy_forces(const IdealData &d, std::vector<double> &out)
{
  out.resize(3 * d.nlocal);
  for (int i = 0; i < d.nlocal; i++)
    for (int c = 0; c < 3; c++) out[3 * i + c] = LAY == SOA ? d.fs[c][i] : d.f[4 * i + c];
}

template <Layout LAY, Law LAW> Result run_ideal(const Problem &p, int steps)
{
  Result res;
  res.name =
      std::string(
          LAY == AOS
              ? "ideal-"
              : (LAY == SOA
                     ? "soa-"
                     : (LAY == VEC
                            ? "vec-"
                            : (LAY == AVX512 ? "avx512-"
                               : LAY == RSQ
                                   ? "rsqrt-"
                                   : (LAY == MIX1 ? "mix-div-"
                                                  : (LAY == MIX2 ? "mix-coef-" : "mix-both-")))))) +
      law_name(LAW);
  IdealData d = ideal_setup(p);
  double tf = 0.0;
  ideal_force<LAY, LAW>(d, tf);
  copy_forces<LAY>(d, res.f_first);
  tf = 0.0;
  g_tmin = 1e300;
  const double dtfm = 0.5 * DT / DENSITY;
  const int nl = d.nlocal;
  auto t0 = Clock::now();
  for (int st = 0; st < steps; st++) {
    if (LAY == SOA) {
      for (int c = 0; c < 3; c++)
        for (int i = 0; i < nl; i++) {
          d.v[4 * i + c] += dtfm * d.fs[c][i];
          d.xs[c][i] += DT * d.v[4 * i + c];
        }
    } else {
      for (int i = 0; i < 4 * nl; i++) {
        d.v[i] += dtfm * d.f[i];
        d.x[i] += DT * d.v[i];
      }
    }
    ideal_force<LAY, LAW>(d, tf);
    if (LAY == SOA) {
      for (int c = 0; c < 3; c++)
        for (int i = 0; i < nl; i++) d.v[4 * i + c] += dtfm * d.fs[c][i];
    } else {
      for (int i = 0; i < 4 * nl; i++) d.v[i] += dtfm * d.f[i];
    }
  }
  res.t_step = secs(t0, Clock::now());
  res.t_force = tf;
  res.t_force_min = g_tmin;
  copy_forces<LAY>(d, res.f_last);
  for (long q = 0; q < d.nb; q++) res.broken += d.state[q] & BROKEN;
  ideal_free(d);
  return res;
}

// ================================================================== split layout
// The split loop in a layout of its own: 7 bytes per bond (int32 partner, uint16 index into
// a small table of distinct {1/r0, c w V, s0}, uint8 state), CSR, x and f AoS4 as in
// ideal-*, f accumulated as force densities directly (coef holds one V). Per node, chunks of
// up to CH intact bonds in three phases:
//   A (scalar): del = x_j - x_i and the table entry into a pdfrac::BondChunk
//   B: the package's chunk kernel (src/core/bond_kernel.cpp: vectorised, multiversioned)
//   C (scalar): f_i += F, f_j -= F (pmb: the next-step s0 of both ends), state bits
struct SplitParam {
  double inv_r0, coef, s0, pad;    // s0: critical stretch (def) or s00 (pmb)
};

struct SplitData {
  int nlocal, nall, ntab;
  long nb;
  double *x, *f, *v, *s0, *s0_new;
  int *start;
  int *partner;
  uint16_t *pidx;
  unsigned char *state;
  SplitParam *tab;
  double alpha;    // pmb: s0_next = s00 - alpha s (runtime value, 0 here)
  const Problem *p;
};

SplitData split_setup(const Problem &p)
{
  SplitData d;
  d.p = &p;
  d.nlocal = p.nlocal;
  d.nall = p.nall;
  d.nb = p.nbonds();
  d.x = aligned<double>(4 * (size_t) p.nall);
  d.f = aligned<double>(4 * (size_t) p.nall);
  d.v = aligned<double>(4 * (size_t) p.nlocal);
  d.s0 = aligned<double>(p.nall);
  d.s0_new = aligned<double>(p.nall);
  d.start = aligned<int>(p.nlocal + 1);
  d.partner = aligned<int>(d.nb);
  d.pidx = aligned<uint16_t>(d.nb);
  d.state = aligned<unsigned char>(d.nb);
  d.alpha = ALPHA;
  // table of distinct (r0, w): keys rounded to 1e-12 relative (r0 of one lattice vector
  // differs between bonds by rounding only); the rounding changes forces by < 1e-12
  std::map<std::pair<long long, long long>, int> key;
  std::vector<SplitParam> tab;
  for (long q = 0; q < d.nb; q++) {
    const long long k0 = llround(p.r0[q] / A_LAT * 1e12), k1 = llround(p.w[q] * 1e12);
    auto it = key.find(std::make_pair(k0, k1));
    int t;
    if (it == key.end()) {
      t = (int) tab.size();
      key[std::make_pair(k0, k1)] = t;
      SplitParam e;
      e.inv_r0 = 1.0 / p.r0[q];
      e.coef = C_MICRO * p.w[q] * p.V;
      e.s0 = S00;
      e.pad = 0.0;
      tab.push_back(e);
    } else
      t = it->second;
    if (t > 65535) {
      fprintf(stderr, "split: more than 65536 distinct bond parameters\n");
      exit(3);
    }
    d.pidx[q] = (uint16_t) t;
    d.partner[q] = p.partner[q];
    d.state[q] = 0;
  }
  d.ntab = (int) tab.size();
  static bool told = false;
  if (!told) {
    printf("split: %d distinct bond parameters {1/r0, c w V, s0} in the table, 7 bytes per bond\n",
           d.ntab);
    told = true;
  }
  d.tab = aligned<SplitParam>(tab.size());
  std::copy(tab.begin(), tab.end(), d.tab);
  for (int i = 0; i <= p.nlocal; i++) d.start[i] = p.start[i];
  for (int i = 0; i < p.nall; i++) d.s0[i] = S00;
  for (int i = 0; i < p.nlocal; i++)
    for (int c = 0; c < 3; c++) {
      d.x[4 * i + c] = p.x0[3 * i + c];
      d.v[4 * i + c] = p.v0[3 * i + c];
    }
  return d;
}

void split_free(SplitData &d)
{
  free(d.x);
  free(d.f);
  free(d.v);
  free(d.s0);
  free(d.s0_new);
  free(d.start);
  free(d.partner);
  free(d.pidx);
  free(d.state);
  free(d.tab);
}

const int SPLIT_CH = pdfrac::BondChunk::kSize;    // default chunk size (64: the fastest here)
const double BIG = 1.0e300;

// trivial phase B (timing of A + C only): linearised force 2 s = r^2/r0^2 - 1, no sqrt or
// division, the same loads and stores as the kernels; multiversioned like them so that it
// costs as little as possible
PDFRAC_VECTOR_CLONES __attribute__((noinline)) int chunk_trivial(int m,
                                                                 pdfrac::BondChunk *__restrict c)
{
  const double *dx = c->dx, *dy = c->dy, *dz = c->dz, *inv_r0 = c->inv_r0, *coef = c->coef;
  double *fx = c->fx, *fy = c->fy, *fz = c->fz, *stretch = c->stretch;
  for (int n = 0; n < m; n++) {
    const double s =
        0.5 * ((dx[n] * dx[n] + dy[n] * dy[n] + dz[n] * dz[n]) * inv_r0[n] * inv_r0[n] - 1.0);
    const double fb = coef[n] * s * inv_r0[n];
    fx[n] = dx[n] * fb;
    fy[n] = dy[n] * fb;
    fz[n] = dz[n] * fb;
    stretch[n] = s;
  }
  return 0;
}

enum SplitB { B_PKG, B_TRIV };

// phase B on m entries (a multiple of BondChunk::kLanes); pmb: one threshold for the chunk
template <Law LAW, SplitB BK> inline int split_b(int m, pdfrac::BondChunk &c, double thr)
{
  if (BK == B_TRIV) return chunk_trivial(m, &c);
  return LAW == PMB ? pdfrac::chunk_pmb_stretch(m, c, thr) : pdfrac::chunk_critical_stretch(m, c);
}

template <Law LAW, int CH, SplitB BK> __attribute__((noinline)) void split_eval(SplitData &d)
{
  const double *__restrict x = d.x;
  double *__restrict f = d.f;
  const int *__restrict start = d.start;
  const int *__restrict pj = d.partner;
  const uint16_t *__restrict pidx = d.pidx;
  const SplitParam *__restrict tab = d.tab;
  unsigned char *__restrict st = d.state;
  const double *__restrict s0 = d.s0;
  double *__restrict s0n = d.s0_new;
  const double alpha = d.alpha;
  // pmb: the kernel takes one threshold per row, min(s0_i, smallest s0 of any node), below
  // which no bond of the row breaks; the few bonds above it are tested exactly in C
  double s0min = BIG;
  if (LAW == PMB)
    for (int j = 0; j < d.nall; j++) s0min = std::min(s0min, s0[j]);
  pdfrac::BondChunk c;
  c.clear();
  long o[pdfrac::BondChunk::kPad];    // A -> C: 4 j, the offset of x_j and f_j
  for (int i = 0; i < d.nlocal; i++) {
    const double xi = x[4 * i], yi = x[4 * i + 1], zi = x[4 * i + 2];
    const double s0i = LAW == PMB ? s0[i] : 0.0, thr = std::min(s0i, s0min);
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, s0ni = -BIG;
    const int bend = start[i + 1];
    for (int b0 = start[i]; b0 < bend; b0 += CH) {
      const int b1 = std::min(b0 + CH, bend);
      // phase A: gather del = x_j - x_i and the bond's table entry, intact bonds only
      int m = 0;
      for (int b = b0; b < b1; b++) {
        const unsigned char sb = st[b];
        if (sb & BROKEN) continue;
        const long oj = 4 * (long) pj[b];
        const double *__restrict xj = x + oj;
        const SplitParam &e = tab[pidx[b]];
        c.dx[m] = xj[0] - xi;
        c.dy[m] = xj[1] - yi;
        c.dz[m] = xj[2] - zi;
        c.inv_r0[m] = e.inv_r0;
        c.coef[m] = e.coef;
        if (LAW == PMB)
          c.s00[m] = e.s0;
        else
          c.s0[m] = (sb & NOFAIL) ? pdfrac::BondChunk::kNever : e.s0;
        o[m] = oj;
        m++;
      }
      if (m == 0) continue;
      // phase B: stretch and force on the chunk (the tail past m made harmless)
      const int nbrk = split_b<LAW, BK>(c.padded(m), c, thr);
      // phase C: accumulate f_i, scatter f_j
      for (int n = 0; n < m; n++) {
        double *__restrict fj = f + o[n];
        fxi += c.fx[n];
        fyi += c.fy[n];
        fzi += c.fz[n];
        fj[0] -= c.fx[n];
        fj[1] -= c.fy[n];
        fj[2] -= c.fz[n];
        if (LAW == PMB) {
          const long j = o[n] >> 2;
          const double cand =
              pdfrac::PmbCriticalStretch::node_s0_candidate(c.s00[n], alpha, c.stretch[n]);
          s0n[j] = std::max(s0n[j], cand);
          s0ni = std::max(s0ni, cand);
        }
      }
      if (nbrk) {    // rare: set the state bits of the bonds that broke (B's stretch)
        int n = 0;
        for (int b = b0; b < b1; b++) {
          const unsigned char sb = st[b];
          if (sb & BROKEN) continue;
          const double s = c.stretch[n];
          const bool brk =
              LAW == PMB
                  ? !(sb & NOFAIL) && pdfrac::PmbCriticalStretch::breaks(s, s0i, s0[o[n] >> 2])
                  : pdfrac::CriticalStretch::breaks(s, c.s0[n]);
          if (brk) st[b] |= BROKEN;
          n++;
        }
      }
    }
    f[4 * i] += fxi;
    f[4 * i + 1] += fyi;
    f[4 * i + 2] += fzi;
    if (LAW == PMB) s0n[i] = std::max(s0n[i], s0ni);
  }
}

template <Law LAW, int CH, SplitB BK> void split_force(SplitData &d, double &tf)
{
  const Problem &p = *d.p;
  const int nl = d.nlocal;
  for (int g = 0; g < p.nghost; g++) {
    const int s = p.gsrc[g];
    for (int c = 0; c < 3; c++) d.x[4 * (nl + g) + c] = d.x[4 * s + c] + p.gshift[3 * g + c];
  }
  memset(d.f, 0, sizeof(double) * 4 * d.nall);
  if (LAW == PMB) {
    for (int g = 0; g < p.nghost; g++) d.s0[nl + g] = d.s0[p.gsrc[g]];
    for (int i = 0; i < d.nall; i++) d.s0_new[i] = -BIG;
  }
  auto t0 = Clock::now();
  split_eval<LAW, CH, BK>(d);
  add_time(tf, t0);
  for (int g = 0; g < p.nghost; g++)
    for (int c = 0; c < 3; c++) d.f[4 * p.gsrc[g] + c] += d.f[4 * (nl + g) + c];
  if (LAW == PMB) {
    for (int g = 0; g < p.nghost; g++)
      d.s0_new[p.gsrc[g]] = std::max(d.s0_new[p.gsrc[g]], d.s0_new[nl + g]);
    for (int i = 0; i < nl; i++) d.s0[i] = d.s0_new[i] == -BIG ? BIG : d.s0_new[i];
  }
}

// the timed velocity-Verlet steps (fix nve) of a flat layout: x, v and f hold n doubles for
// the local nodes (3 or 4 per node), force(tf) computes one step's forces
template <class Force>
void timed_steps(Result &res, double *x, double *v, const double *f, int n, int steps, Force force)
{
  double tf = 0.0;
  g_tmin = 1e300;
  const double dtfm = 0.5 * DT / DENSITY;
  auto t0 = Clock::now();
  for (int st = 0; st < steps; st++) {
    for (int i = 0; i < n; i++) {
      v[i] += dtfm * f[i];
      x[i] += DT * v[i];
    }
    force(tf);
    for (int i = 0; i < n; i++) v[i] += dtfm * f[i];
  }
  res.t_step = secs(t0, Clock::now());
  res.t_force = tf;
  res.t_force_min = g_tmin;
}

template <Law LAW, int CH, SplitB BK> Result run_split(const Problem &p, int steps)
{
  Result res;
  SplitData d = split_setup(p);
  double tf = 0.0;
  split_force<LAW, CH, BK>(d, tf);
  res.f_first.resize(3 * d.nlocal);
  for (int i = 0; i < d.nlocal; i++)
    for (int c = 0; c < 3; c++) res.f_first[3 * i + c] = d.f[4 * i + c];
  timed_steps(res, d.x, d.v, d.f, 4 * d.nlocal, steps,
              [&d](double &t) { split_force<LAW, CH, BK>(d, t); });
  res.f_last.resize(3 * d.nlocal);
  for (int i = 0; i < d.nlocal; i++)
    for (int c = 0; c < 3; c++) res.f_last[3 * i + c] = d.f[4 * i + c];
  for (long q = 0; q < d.nb; q++) res.broken += d.state[q] & BROKEN;
  split_free(d);
  return res;
}

// phase B alone: the package's kernel on a chunk of node 0's bonds (in L1, as in the loop),
// called as often as the split loop calls it and with the same sizes, per step
template <Law LAW> Result run_split_bonly(const Problem &p, int steps)
{
  typedef pdfrac::BondChunk Chunk;
  Result res;
  SplitData d = split_setup(p);
  std::vector<int> sizes;
  for (int i = 0; i < d.nlocal; i++)
    for (int b0 = d.start[i]; b0 < d.start[i + 1]; b0 += SPLIT_CH) {
      const int m = std::min(b0 + SPLIT_CH, d.start[i + 1]) - b0;
      sizes.push_back((m + Chunk::kLanes - 1) / Chunk::kLanes * Chunk::kLanes);
    }
  Chunk c;
  c.clear();
  for (int n = 0; n < SPLIT_CH; n++) {
    const int b = n % (d.start[1] - d.start[0]);
    const SplitParam &e = d.tab[d.pidx[b]];
    c.dx[n] = (1.0 + 1e-3 * (n % 3)) / e.inv_r0;    // s = 0 .. 2e-3
    c.dy[n] = c.dz[n] = 0.0;
    c.inv_r0[n] = e.inv_r0;
    c.coef[n] = e.coef;
    c.s0[n] = S00;
  }
  const long nchunk = (long) sizes.size();
  double sink = 0.0;
  auto t0 = Clock::now();
  double tmin = 1e300;
  for (int st = 0; st < steps; st++) {
    const auto ts = Clock::now();
    long nb = 0;
    for (long k = 0; k < nchunk; k++) {
      nb += LAW == PMB ? pdfrac::chunk_pmb_stretch(sizes[k], c, S00)
                       : pdfrac::chunk_critical_stretch(sizes[k], c);
      sink += c.fx[k & 7];
    }
    if (nb) sink += 1.0;
    tmin = std::min(tmin, secs(ts, Clock::now()));
  }
  res.t_force = res.t_step = secs(t0, Clock::now());
  res.t_force_min = tmin;
  if (sink == 12345.678) printf(" ");
  split_free(d);
  return res;
}

// ================================================================== the package's loop
// pdfrac::run_bond_loop (src/core/bond_loop.h) with the package's chunk kernels, given what
// PairPDBond::eval() gives it (src/pair_pd_bond_loop.cpp): each bond stored once, on the
// node from which it points into the lower half space, z first (FixPDFamily); rows of
// maxbond partners (local indices, ghost images included) and uint16 geometry indices
// (2 x table entry + no-fail bit) into a table of BondCoef in pairs (2k + 1: the no-fail
// twin of 2k); x and f 3 per node as atom->x and atom->f; the volumes, all equal, in the
// coefficients (UNIFORM); the partners' sums in rows of four doubles per node (32-byte
// aligned), zeroed and folded into f by the loop itself.
typedef int Tag;    // tagint of LAMMPS's default (smallbig) build

struct UnitData {
  int nlocal, nall, maxbond;
  double *x, *f, *v;              // 3 per node (v: local nodes)
  double *vfrac, *s0, *s0next;    // per node
  int *type, *nbond, *zeros;
  Tag *tag;
  Tag **partner;
  uint16_t **gindex;
  std::vector<pdfrac::BondCoef> coefs;
  std::vector<double> partner_store;
  double *partner_rows;
  // PairPDBond::s0_track_next: with alpha = 0 compat pmb recomputes the node s0 only on the
  // first step after a setup and after a step in which a bond broke
  bool track_next;
  long broken;
  const Problem *p;
};

UnitData unit_setup(const Problem &p)
{
  UnitData d;
  d.p = &p;
  d.nlocal = p.nlocal;
  d.nall = p.nall;
  d.maxbond = p.maxbond;
  d.x = aligned<double>(3 * (size_t) p.nall);
  d.f = aligned<double>(3 * (size_t) p.nall);
  d.v = aligned<double>(3 * (size_t) p.nlocal);
  d.vfrac = aligned<double>(p.nall);
  d.s0 = aligned<double>(p.nall);
  d.s0next = aligned<double>(p.nall);
  d.type = aligned<int>(p.nall);
  d.tag = aligned<Tag>(p.nall);
  d.nbond = aligned<int>(p.nlocal);
  d.zeros = aligned<int>(p.nlocal);
  d.partner = create2d<Tag>(p.nlocal, p.maxbond);
  d.gindex = create2d<uint16_t>(p.nlocal, p.maxbond);
  for (int i = 0; i < p.nall; i++) {
    d.vfrac[i] = p.V;
    d.type[i] = 1;
    d.tag[i] = 1 + (i < p.nlocal ? i : p.gsrc[i - p.nlocal]);
    // atom style peri's s0 before peri/pmb's first step sets it
    d.s0[i] = DBL_MAX;
  }
  // the table: one entry per distinct (r0, weight), sorted as FixPDFamily sorts it; r0 of
  // the same lattice vector may differ by rounding, and each value is an entry of its own
  std::map<std::pair<double, double>, int> entry;
  for (long q = 0; q < p.nbonds(); q++) entry[std::make_pair(p.r0[q], p.w[q])] = 0;
  if (entry.size() > 32767) {
    fprintf(stderr, "unit: more than 32767 distinct bond geometries\n");
    exit(3);
  }
  for (auto &g : entry) {
    g.second = (int) d.coefs.size();
    const double r0 = g.first.first, w = g.first.second, cw = C_MICRO * w;
    // as PairPDBond::update_bond_coefficients: 1/r0, c w, c w V, s00, alpha, r0, w
    const pdfrac::BondCoef e{1.0 / r0, cw, cw * p.V, S00, ALPHA, r0, w, false, 0};
    d.coefs.push_back(e);
    d.coefs.push_back(e);
    d.coefs.back().nofail = true;
  }
  for (int i = 0; i < p.nlocal; i++) {
    d.nbond[i] = p.start[i + 1] - p.start[i];
    for (int b = 0; b < d.nbond[i]; b++) {
      const int q = p.start[i] + b;
      d.partner[i][b] = p.partner[q];
      d.gindex[i][b] = (uint16_t) entry[std::make_pair(p.r0[q], p.w[q])];
    }
    for (int c = 0; c < 3; c++) {
      d.x[3 * i + c] = p.x0[3 * i + c];
      d.v[3 * i + c] = p.v0[3 * i + c];
    }
  }
  static bool told = false;
  if (!told) {
    printf("unit: %d distinct bond geometries (%d BondCoef with the no-fail twins), 6 bytes per "
           "bond; bond kernel %s\n",
           (int) entry.size(), (int) d.coefs.size(), pdfrac::chunk_kernel_isa());
    told = true;
  }
  // PairPD::grow_partner_rows and partner_rows: a row never straddles two cache lines
  d.partner_store.resize(4 * (size_t) p.nall + 4);
  const auto at = reinterpret_cast<std::uintptr_t>(d.partner_store.data());
  d.partner_rows = reinterpret_cast<double *>((at + 31) & ~(std::uintptr_t) 31);
  d.track_next = true;    // PairPDBond::setup
  d.broken = 0;
  return d;
}

void unit_free(UnitData &d)
{
  free(d.x);
  free(d.f);
  free(d.v);
  free(d.vfrac);
  free(d.s0);
  free(d.s0next);
  free(d.type);
  free(d.tag);
  free(d.nbond);
  free(d.zeros);
  destroy2d(d.partner);
  destroy2d(d.gindex);
}

// FixPDFamily::remove_bonds (one part): each broken bond (ascending b) replaced by the row's
// last, from the back
void unit_remove(UnitData &d, int i, const int *b, int n)
{
  for (int k = n - 1; k >= 0; k--) {
    const int last = --d.nbond[i];
    d.partner[i][b[k]] = d.partner[i][last];
    d.gindex[i][b[k]] = d.gindex[i][last];
  }
}

template <class Law> void unit_loop(UnitData &d, pdfrac::BondLoopOutput &out, double &tf)
{
  pdfrac::BondLoopInput<Tag> in;
  in.x = d.x;
  in.vfrac = d.vfrac;
  in.s0node = d.s0;
  in.type = d.type;
  in.tag = d.tag;
  in.nall = d.nall;
  in.nbond = d.nbond;
  in.partner = d.partner;
  in.no_bonds_before = d.zeros;
  in.maxbond = d.maxbond;
  in.node_damage = nullptr;
  in.damage_values = nullptr;
  // PairPDBond::begin_step and setup for compat pmb with one s00 and alpha = 0 (not the
  // step the bonds appear in, nor LAMMPS's per-bond rule, which equals it here)
  in.may_break_pmb = true;
  in.threshold_is_s00 = ALPHA == 0.0;
  in.pmb_per_bond = false;
  in.s0_uniform = S00;
  in.pmb_s00_min = S00;
  in.pmb_alpha_max = ALPHA;
  in.smin = nullptr;
  in.uniform_volume = true;
  in.eflag_global = in.eflag_atom = in.vflag_global = in.vflag_atom = in.vflag_either = false;
  const pdfrac::TableGeometry geometry{d.coefs.data(), d.gindex};
  auto remove = [&d](int i, const int *b, int n) { unit_remove(d, i, b, n); };
  auto t0 = Clock::now();
  pdfrac::run_bond_loop<3, Law, pdfrac::LinearBondForce, pdfrac::TableGeometry, 0, 1>(
      in, 0, d.nlocal, out, geometry, remove);
  add_time(tf, t0);
}

// forward comm (ghost x, s0), zero f, the package's loop, reverse comm (f, next s0)
template <Law LAW> void unit_force(UnitData &d, double &tf)
{
  const Problem &p = *d.p;
  const int nl = d.nlocal;
  for (int g = 0; g < p.nghost; g++) {
    const int s = p.gsrc[g];
    for (int c = 0; c < 3; c++) d.x[3 * (nl + g) + c] = d.x[3 * s + c] + p.gshift[3 * g + c];
    d.s0[nl + g] = d.s0[s];
  }
  memset(d.f, 0, sizeof(double) * 3 * d.nall);
  // PairPDBond::begin_step: the law of this step
  const bool track = LAW == PMB && (ALPHA != 0.0 || d.track_next);
  if (track)
    for (int i = 0; i < d.nall; i++) d.s0next[i] = -DBL_MAX;
  double *f[1] = {d.f};
  pdfrac::BondLoopOutput out;
  out.f = f;
  out.eatom = nullptr;
  out.vatom = nullptr;
  out.s0next = d.s0next;
  out.intact = nullptr;
  out.partner = d.partner_rows;
  out.eng = out.eng_broken = 0.0;
  for (double &w : out.virial) w = 0.0;
  out.nbreak = out.nonfinite = 0;
  if (LAW == DEF)
    unit_loop<pdfrac::CriticalStretch>(d, out, tf);
  else if (track)
    unit_loop<pdfrac::PmbCriticalStretch>(d, out, tf);
  else
    unit_loop<pdfrac::PmbFrozenCriticalStretch>(d, out, tf);
  if (out.nonfinite) {
    fprintf(stderr, "non-finite force on node %ld\n", (long) out.nonfinite);
    exit(2);
  }
  for (int g = 0; g < p.nghost; g++)
    for (int c = 0; c < 3; c++) d.f[3 * p.gsrc[g] + c] += d.f[3 * (nl + g) + c];
  // PairPDBond::end_step: each node's s0 for the next step, the max over both ends
  if (track) {
    for (int g = 0; g < p.nghost; g++)
      d.s0next[p.gsrc[g]] = std::max(d.s0next[p.gsrc[g]], d.s0next[nl + g]);
    for (int i = 0; i < nl; i++) d.s0[i] = d.s0next[i] == -DBL_MAX ? DBL_MAX : d.s0next[i];
  }
  d.track_next = out.nbreak > 0;
  d.broken += out.nbreak;
}

template <Law LAW> Result run_unit(const Problem &p, int steps)
{
  Result res;
  res.name = std::string("unit-") + law_name(LAW);
  UnitData d = unit_setup(p);
  const int n3 = 3 * d.nlocal;
  double tf = 0.0;
  unit_force<LAW>(d, tf);
  res.f_first.assign(d.f, d.f + n3);
  timed_steps(res, d.x, d.v, d.f, n3, steps, [&d](double &t) { unit_force<LAW>(d, t); });
  res.f_last.assign(d.f, d.f + n3);
  res.broken = d.broken;
  unit_free(d);
  return res;
}

// ================================================================== checks, driver
double force_diff(const std::vector<double> &a, const std::vector<double> &ref)
{
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < ref.size() / 3; i++) {
    double dn = 0.0, rn = 0.0;
    for (int c = 0; c < 3; c++) {
      const double e = a[3 * i + c] - ref[3 * i + c];
      dn += e * e;
      rn += ref[3 * i + c] * ref[3 * i + c];
    }
    num = std::max(num, std::sqrt(dn));
    den = std::max(den, std::sqrt(rn));
  }
  return den > 0.0 ? num / den : (num > 0.0 ? 1.0 : 0.0);
}

// LAMMPS "write_dump ... custom id fx fy fz modify sort id": 9 header lines, then rows
bool read_dump(const char *path, int natoms, std::vector<double> &out)
{
  FILE *fp = fopen(path, "r");
  if (!fp) return false;
  char line[512];
  for (int k = 0; k < 9; k++)
    if (!fgets(line, sizeof line, fp)) {
      fclose(fp);
      return false;
    }
  out.assign(3 * natoms, 0.0);
  int rows = 0;
  long id;
  double f[3];
  while (fscanf(fp, "%ld %lf %lf %lf", &id, &f[0], &f[1], &f[2]) == 4) {
    if (id < 1 || id > natoms) break;
    for (int c = 0; c < 3; c++) out[3 * (id - 1) + c] = f[c];
    rows++;
  }
  fclose(fp);
  return rows == natoms;
}

typedef Result (*Runner)(const Problem &, int);
struct Variant {
  const char *name;
  Runner run;
  int kind;     // 0: checked; 1: timing only (forces not comparable)
  bool down;    // the bonds stored as the package stores them (build)
};

}    // namespace

int main(int argc, char **argv)
{
  int steps = 200, repeat = 3;
  const char *f0path = nullptr, *f1path = nullptr;
  std::string only;
  for (int a = 1; a < argc; a++) {
    const std::string s = argv[a];
    if ((s == "-n" || s == "--steps") && a + 1 < argc)
      steps = atoi(argv[++a]);
    else if ((s == "-r" || s == "--repeat") && a + 1 < argc)
      repeat = atoi(argv[++a]);
    else if (s == "--f0" && a + 1 < argc)
      f0path = argv[++a];
    else if (s == "--f1" && a + 1 < argc)
      f1path = argv[++a];
    else if (s == "--only" && a + 1 < argc)
      only = std::string(",") + argv[++a] + ",";
    else {
      fprintf(stderr, "usage: %s [-n STEPS] [-r REPEAT] [--f0 DUMP] [--f1 DUMP] [--only A,B]\n",
              argv[0]);
      return 1;
    }
  }
  if (steps < 1 || repeat < 1) return 1;

  const Problem p = build(NC, false), pdown = build(NC, true);
  const long nb = p.nbonds();
  printf("ideal bond loop: periodic %d^3 sc block, %d nodes, %d ghosts, %d bonds per node stored, "
         "%ld bonds (each once), %d steps, %d repeats\n",
         NC, p.nlocal, p.nghost, p.maxbond, nb, steps, repeat);
  if (nb != 249856 || p.maxbond != 61 || pdown.nbonds() != nb || pdown.maxbond != 61) {
    printf("ERROR: expected 249856 bonds, 61 per node\n");
    return 1;
  }
#ifdef __AVX512F__
  printf("compiled with AVX-512 (-march=native)\n");
#elif defined(__AVX2__)
  printf("compiled with AVX2\n");
#else
  printf("compiled for baseline x86-64 (SSE2)\n");
#endif

  const Variant variants[] = {
      // the package's loop and kernels first: the reference of the checks
      {"unit-pmb", run_unit<PMB>, 0, true},
      {"unit-def", run_unit<DEF>, 0, true},
      {"pkg-def", run_pkg<DEF>},
      {"pkg-pmb", run_pkg<PMB>},
      {"ideal-def", run_ideal<AOS, DEF>},
      {"ideal-pmb", run_ideal<AOS, PMB>},
      {"ideal-pmb-a0", run_ideal<AOS, PMB_A0>},
      {"soa-def", run_ideal<SOA, DEF>},
      {"vec-def", run_ideal<VEC, DEF>},
      {"mix-div-def", run_ideal<MIX1, DEF>},
      {"mix-coef-def", run_ideal<MIX2, DEF>},
      {"mix-both-def", run_ideal<MIX3, DEF>},
#ifdef __AVX512F__
      {"avx512-def", run_ideal<AVX512, DEF>},
      {"rsqrt-def", run_ideal<RSQ, DEF>},
#endif
      // split: chunk size SPLIT_CH (64, the fastest here) is the default (split-def,
      // split-pmb); -c16 / -c32 the others; -AC: phase B trivial (A + C alone), -B: the
      // package's kernel alone on L1-resident chunk arrays
      {"split-def", run_split<DEF, SPLIT_CH, B_PKG>},
      {"split-pmb", run_split<PMB, SPLIT_CH, B_PKG>},
      {"split-def-c16", run_split<DEF, 16, B_PKG>},
      {"split-pmb-c16", run_split<PMB, 16, B_PKG>},
      {"split-def-c32", run_split<DEF, 32, B_PKG>},
      {"split-pmb-c32", run_split<PMB, 32, B_PKG>},
      {"split-def-AC", run_split<DEF, SPLIT_CH, B_TRIV>, 1},
      {"split-pmb-AC", run_split<PMB, SPLIT_CH, B_TRIV>, 1},
      {"split-def-B", run_split_bonly<DEF>, 1},
      {"split-pmb-B", run_split_bonly<PMB>, 1},
  };
  const int nv = sizeof(variants) / sizeof(variants[0]);
  printf("bond kernel (src/core/bond_kernel.cpp, unit-* and split-*): %s\n",
         pdfrac::chunk_kernel_isa());
  std::vector<std::vector<Result>> res(nv);
  for (int k = 0; k < repeat; k++)
    for (int v = 0; v < nv; v++) {
      if (!only.empty() &&
          only.find(std::string(",") + variants[v].name + ",") == std::string::npos)
        continue;
      res[v].push_back(variants[v].run(variants[v].down ? pdown : p, steps));
    }

  // checks: every variant against the first one run
  int ref = -1;
  for (int v = 0; v < nv && ref < 0; v++)
    if (!res[v].empty() && variants[v].kind != 1) ref = v;
  if (ref < 0) return 1;
  int fail = 0;
  const double tol = 1e-10;
  // the reference and the package's own loop against LAMMPS pd/bond
  const char *paths[2] = {f0path, f1path};
  std::vector<double> lmp[2];
  for (int w = 0; w < 2; w++)
    if (paths[w] && !read_dump(paths[w], p.nlocal, lmp[w])) {
      printf("ERROR: cannot read %d force rows from %s\n", p.nlocal, paths[w]);
      fail = 1;
      paths[w] = nullptr;
    }
  for (int v = 0; v < nv; v++) {
    if (res[v].empty() || (v != ref && strncmp(variants[v].name, "unit-", 5) != 0)) continue;
    for (int w = 0; w < 2; w++) {
      if (!paths[w]) continue;
      const auto &mine = w == 0 ? res[v][0].f_first : res[v][0].f_last;
      const double dl = force_diff(mine, lmp[w]);
      printf("%s vs LAMMPS pd/bond dump %s: max|f - f_lmp| / max|f_lmp| = %.3e%s\n",
             variants[v].name, paths[w], dl, dl <= 1e-9 ? "" : "  FAILED (> 1e-9)");
      if (!(dl <= 1e-9)) fail = 1;
    }
  }
  printf("\n%-17s %10s %10s %10s %10s %9s %8s %9s %s\n", "variant", "step Mb/s", "force Mb/s",
         "ns/bond", "ms/step", "max dF/F", "broken", "ns/b best",
         "(fastest of repeats; force = bond loop only; ns/b best: fastest single step)");
  for (int v = 0; v < nv; v++) {
    if (res[v].empty()) continue;
    double worst = 0.0;
    long broken = 0;
    const bool timing_only = variants[v].kind == 1;
    if (!timing_only)
      for (auto &r : res[v]) {
        worst = std::max(worst, force_diff(r.f_first, res[ref][0].f_first));
        worst = std::max(worst, force_diff(r.f_last, res[ref][0].f_last));
        broken += r.broken;
      }
    auto bs = *std::min_element(res[v].begin(), res[v].end(), [](const Result &a, const Result &b) {
      return a.t_step < b.t_step;
    });
    auto bf = *std::min_element(res[v].begin(), res[v].end(), [](const Result &a, const Result &b) {
      return a.t_force < b.t_force;
    });
    const double nbu = (double) nb * steps;
    double tmin = 1e300;
    for (auto &r : res[v]) tmin = std::min(tmin, r.t_force_min);
    const double nsmin = tmin / (double) nb * 1e9;
    if (timing_only)
      printf("%-17s %10.1f %10.1f %10.3f %10.3f %9s %8s %9.3f (timing only)\n", variants[v].name,
             nbu / bs.t_step / 1e6, nbu / bf.t_force / 1e6, bf.t_force / nbu * 1e9,
             bs.t_step / steps * 1e3, "-", "-", nsmin);
    else
      printf("%-17s %10.1f %10.1f %10.3f %10.3f %9.1e %8ld %9.3f\n", variants[v].name,
             nbu / bs.t_step / 1e6, nbu / bf.t_force / 1e6, bf.t_force / nbu * 1e9,
             bs.t_step / steps * 1e3, worst, broken, nsmin);
    printf("RESULT %s step_Mbps %.3f force_Mbps %.3f best_step_ns_per_bond %.4f\n",
           variants[v].name, nbu / bs.t_step / 1e6, nbu / bf.t_force / 1e6, nsmin);
    if (!(worst <= tol) || broken) {
      printf("  FAILED: forces differ from %s by %.2e (tolerance %.0e) or bonds broke\n",
             variants[ref].name, worst, tol);
      fail = 1;
    }
  }
  printf("%s\n", fail ? "FAILED" : "OK: all variants agree");
  return fail;
}
