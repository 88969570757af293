/* PDFRAC: the two bond loops of the linear peridynamic solid, free of LAMMPS.
   A step of the state-based model needs every node's dilatation before any bond force:
   the first loop sums each node's dilatation over its intact bonds (both ends of each
   stored bond) and keeps every bond's length; the second reads the lengths back and adds
   the bond forces. Between the two, the caller completes the sums (ghosts to owners),
   turns them into theta and hands theta / m and 1 / m of every node to the second loop.
   Each bond's constants that do not change in a run (omega, its products with the
   reference length and the partial-volume weight, the moduli of its two ends) come from
   a table of the family's distinct geometries, or are made per bond. */
#ifndef PDFRAC_CORE_LPS_LOOP_H
#define PDFRAC_CORE_LPS_LOOP_H

#include "core/lps.h"

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace pdfrac {

// the constants of one bond geometry. The force on the storing node i is
//   V_j omega w (a_i (theta_i/m_i + theta_j/m_j) + b_i e (1/m_i + 1/m_j)) along the bond
// and on j the same with a_j, b_j and V_i: a = A r0 and b = B of the force state
// (core/lps.h), the same at both ends except in peri/lps's compatibility mode, where each
// end has the moduli of its own type
struct LpsBondCoef {
  double r0, weight;
  double dilatation;    // omega r0 w: the dilatation sum's term per extension and volume
  double force;         // omega w
  double a_i, a_j, b_i, b_j;
  double e_crit;        // s0 r0: the extension that breaks the bond (DBL_MAX: no-fail)
  double s00, alpha;    // peri/lps's rule: s0 = s00 - alpha s_min
  double r0_over_d;     // |xi| / d, for the deviatoric extension e - theta |xi| / d
  bool nofail;
};

// the table of distinct geometries: each bond stores 2 x entry + no-fail bit
struct LpsTableGeometry {
  const LpsBondCoef *coefs;
  const std::uint16_t *const *index;
  const LpsBondCoef &get(int i, int b) const { return coefs[index[i][b]]; }
};

// what the loops read: nodes (local, then ghost) and rows of stored bonds
template <class Tag> struct LpsLoopInput {
  const double *x;        // 3 per node
  const double *vfrac;    // node volumes
  const int *nbond;
  const Tag *const *partner;    // local indices
};

// which of the two loops sees a bond that breaks: Silling's order breaks it before it
// carries force (in the first loop), peri/lps's after its force in this step (second loop)
enum class LpsBreakOrder { BeforeForce, AfterForce };

// peri/lps's extension guard: |e| below 2.2204e-16 is taken as zero
inline double lps_peri_extension(double e)
{
  return std::fabs(e) < 2.2204e-16 ? 0.0 : e;
}

/* ----------------------------------------------------------------------
   first loop: rows [ifrom, ito), whose bonds are length[k0...]. sum (local and ghost)
   gets sum_j omega r0 e V_j w at both ends of every intact bond; a bond that breaks now
   (BeforeForce) gets length -1 and goes to `broken` as (row, bond)
------------------------------------------------------------------------- */

template <LpsBreakOrder ORDER, class Tag, class Geometry>
void lps_dilatation_loop(const LpsLoopInput<Tag> &in, const Geometry &geometry, int ifrom, int ito,
                         std::size_t k0, double *length, double *sum,
                         std::vector<std::pair<int, int>> &broken)
{
  const double *const x = in.x;
  const double *const vfrac = in.vfrac;
  std::size_t k = k0;
  for (int i = ifrom; i < ito; i++) {
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2], vi = vfrac[i];
    const Tag *const row = in.partner[i];
    const int n = in.nbond[i];
    // the row's own sum in a register (sum[j] may alias sum[i] as far as the compiler knows)
    double si = 0.0;
    for (int b = 0; b < n; b++, k++) {
      const int j = (int) row[b];
      const LpsBondCoef &c = geometry.get(i, b);
      const double dx = x[3 * j] - xi, dy = x[3 * j + 1] - yi, dz = x[3 * j + 2] - zi;
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      double e = r - c.r0;
      if (ORDER == LpsBreakOrder::BeforeForce && e > c.e_crit) {
        length[k] = -1.0;
        broken.emplace_back(i, b);
        continue;
      }
      if (ORDER == LpsBreakOrder::AfterForce) e = lps_peri_extension(e);
      length[k] = r;
      const double term = c.dilatation * e;
      si += term * vfrac[j];
      sum[j] += term * vi;
    }
    sum[i] += si;
  }
}

/* ----------------------------------------------------------------------
   second loop: the bond forces, from each node's theta / m and 1 / m (local and ghost)
------------------------------------------------------------------------- */

// per node, what the force state needs: u = theta / m, v = 1 / m (0 without a family)
struct LpsNodeState {
  const double *u, *v, *theta;
};

// peri/lps's breaking after the force, how much of it a step needs
enum class LpsPeriTracking {
  None,       // the step right after the build (peri/lps's setup): nothing breaks
  Uniform,    // alpha = 0 and one s00: every bond's threshold is s00 (e > s00 r0)
  Full        // the node state below
};

// node state of the previous step, and the running extremes of this one (both ends of
// every bond, ghosts included)
struct LpsPeriBreaking {
  bool per_bond;           // s > s00 - alpha max(smin_i, smin_j) (LAMMPS 4 Jul 2026 on)
  const double *s0node;    // else s > min(s0_i, s0_j)
  const double *smin;      // the per-bond rule's node state
  double *neg_s0_next;     // running min of -(s00 - alpha s): max of the next s0
  double *smin_next;       // running min of s
};

struct LpsLoopOutput {
  double *f = nullptr;    // 3 per node
  double *eatom = nullptr;
  double **vatom = nullptr;
  double eng = 0.0, virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  bool eflag_global = false, eflag_atom = false, vflag_global = false, vflag_atom = false;
  // the deviatoric energy of a bond end: 1/2 of (B / (2 m)) omega (e^d)^2 V w as peri/lps
  // tallies it, or all of it
  double energy_share = 1.0;
  std::int64_t nonfinite_row = -1;                       // a row with a non-finite force (-1: none)
  std::vector<std::pair<int, int>> *broken = nullptr;    // AfterForce: the bonds that broke
};

// one bond's energy (both ends' deviatoric shares) and virial
inline void lps_tally_bond(const LpsBondCoef &c, int i, int j, double e, double ai, double aj,
                           double vi, double vj, double dx, double dy, double dz,
                           const LpsNodeState &node, LpsLoopOutput &out)
{
  const double edi = e - node.theta[i] * c.r0_over_d;
  const double edj = e - node.theta[j] * c.r0_over_d;
  const double wi = out.energy_share * 0.5 * c.b_i * node.v[i] * c.force * edi * edi * vj;
  const double wj = out.energy_share * 0.5 * c.b_j * node.v[j] * c.force * edj * edj * vi;
  if (out.eflag_global) out.eng += wi + wj;
  if (out.eflag_atom) {
    out.eatom[i] += wi;
    out.eatom[j] += wj;
  }
  // the pair force on i is V_i V_j a (x_j - x_i); virial (x_i - x_j) F_i, with peri/lps's
  // mean of the two ends' forces
  const double fv = -0.5 * (ai + aj) * vi * vj;
  const double w6[6] = {dx * dx * fv, dy * dy * fv, dz * dz * fv,
                        dx * dy * fv, dx * dz * fv, dy * dz * fv};
  if (out.vflag_global)
    for (int m = 0; m < 6; m++) out.virial[m] += w6[m];
  if (out.vflag_atom)
    for (int m = 0; m < 6; m++) {
      out.vatom[i][m] += 0.5 * w6[m];
      out.vatom[j][m] += 0.5 * w6[m];
    }
}

template <LpsBreakOrder ORDER, int EVFLAG, LpsPeriTracking PERI = LpsPeriTracking::None, class Tag,
          class Geometry>
void lps_force_loop(const LpsLoopInput<Tag> &in, const Geometry &geometry, int ifrom, int ito,
                    std::size_t k0, const double *length, const LpsNodeState &node,
                    const LpsPeriBreaking *peri, LpsLoopOutput &out)
{
  const double *const x = in.x;
  const double *const vfrac = in.vfrac;
  const double *const u = node.u;
  const double *const v = node.v;
  double *const f = out.f;
  std::size_t k = k0;
  for (int i = ifrom; i < ito; i++) {
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2], vi = vfrac[i];
    const Tag *const row = in.partner[i];
    const int n = in.nbond[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (int b = 0; b < n; b++, k++) {
      const double r = length[k];
      if (r < 0.0) continue;
      const int j = (int) row[b];
      const LpsBondCoef &c = geometry.get(i, b);
      const double dx = x[3 * j] - xi, dy = x[3 * j + 1] - yi, dz = x[3 * j + 2] - zi;
      double e = r - c.r0;
      if (ORDER == LpsBreakOrder::AfterForce) e = lps_peri_extension(e);
      const double uij = u[i] + u[j], vij = v[i] + v[j];
      const double ti = c.force * (c.a_i * uij + c.b_i * e * vij);
      const double tj =
          ORDER == LpsBreakOrder::AfterForce ? c.force * (c.a_j * uij + c.b_j * e * vij) : ti;
      const double ai = r > 0.0 ? ti / r : 0.0, aj = r > 0.0 ? tj / r : 0.0;
      const double fj = aj * vi, fi = ai * vfrac[j];
      fxi += fi * dx;
      fyi += fi * dy;
      fzi += fi * dz;
      f[3 * j] -= fj * dx;
      f[3 * j + 1] -= fj * dy;
      f[3 * j + 2] -= fj * dz;
      if (ORDER == LpsBreakOrder::AfterForce && PERI == LpsPeriTracking::Uniform) {
        if (e > c.e_crit) out.broken->emplace_back(i, b);
      } else if (ORDER == LpsBreakOrder::AfterForce && PERI == LpsPeriTracking::Full) {
        const double s = e / c.r0;
        const double s0 = peri->per_bond ? c.s00 - c.alpha * std::fmax(peri->smin[i], peri->smin[j])
                                         : std::fmin(peri->s0node[i], peri->s0node[j]);
        if (s > s0 && !c.nofail) out.broken->emplace_back(i, b);
        const double next = -(c.s00 - c.alpha * s);
        peri->neg_s0_next[i] = std::fmin(peri->neg_s0_next[i], next);
        peri->neg_s0_next[j] = std::fmin(peri->neg_s0_next[j], next);
        peri->smin_next[i] = std::fmin(peri->smin_next[i], s);
        peri->smin_next[j] = std::fmin(peri->smin_next[j], s);
      }
      if (EVFLAG) lps_tally_bond(c, i, j, e, ai, aj, vi, vfrac[j], dx, dy, dz, node, out);
    }
    f[3 * i] += fxi;
    f[3 * i + 1] += fyi;
    f[3 * i + 2] += fzi;
    if (!std::isfinite(fxi + fyi + fzi) && out.nonfinite_row < 0) out.nonfinite_row = i;
  }
}

}    // namespace pdfrac

#endif
