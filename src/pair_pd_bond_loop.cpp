/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond, one step: the bond loop, its bookkeeping and node damage
------------------------------------------------------------------------- */

#include "pair_pd_bond.h"

#include "atom.h"
#include "comm.h"
#include "core/bond_kernel.h"
#include "core/damage_law.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "memory.h"
#include "neighbor.h"
#include "pdfrac_compat.h"
#include "update.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <type_traits>

using namespace LAMMPS_NS;
using pdfrac::PmbCriticalStretch;
using pdfrac::PmbFrozenCriticalStretch;
using pdfrac::PmbUniformCriticalStretch;

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   one step: begin_step (bookkeeping), the bond loop and the contact loop over all local
   nodes into the LAMMPS arrays, end_step (communication of the bookkeeping)
------------------------------------------------------------------------- */

void PairPDBond::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  begin_step();
  LoopOutput out = serial_output();
  bond_loop(0, atom->nlocal, out);
  contact_loop(0, (int) contact_pairs.size(), out);
  eng_vdwl += out.eng;
  for (int k = 0; k < 6; k++) virial[k] += out.virial[k];
  end_step(out);
}

PairPDBond::LoopOutput PairPDBond::serial_output()
{
  LoopOutput out;
  out.f = atom->f;
  out.eatom = eatom;
  out.vatom = vatom;
  out.s0next = s0_new;
  out.intact = intact_now;
  out.partner = partner_rows(0);
  out.eng = 0.0;
  for (double &v : out.virial) v = 0.0;
  out.nbreak = 0;
  out.eng_broken = 0.0;
  out.broken_events = track_broken ? &broken_events : nullptr;
  out.nonfinite = 0;
  return out;
}

void PairPDBond::grow_partner_rows(int nslots)
{
  if ((int) partner_store.size() < nslots) partner_store.resize(nslots);
  const size_t need = 4 * (size_t) (atom->nlocal + atom->nghost) + 4;
  for (int k = 0; k < nslots; k++)
    if (partner_store[k].size() < need) partner_store[k].resize(need);
}

double *PairPDBond::partner_rows(int slot)
{
  // a row never straddles two cache lines
  const auto at = reinterpret_cast<std::uintptr_t>(partner_store[slot].data());
  return reinterpret_cast<double *>((at + 31) & ~(std::uintptr_t) 31);
}

void PairPDBond::begin_step(bool contact_scan)
{
  // a run without setup ('run N pre no') finds the partners as IDs
  family->ensure_local();
  if (coef_version != family->geometry_version()) update_bond_coefficients();
  const int nall = atom->nlocal + atom->nghost;
  pmb_tracking = compat_pmb && (!all_alpha_zero || s0_track_next || family->fresh);
  track_min_stretch = pmb_tracking && (uniform_pmb_alpha || pmb_per_bond);
  // (the per-bond rule takes s00 from the first step on: peri/pmb's smin starts at -DBL_MAX)
  threshold_is_s00 = uniform_s00 && all_alpha_zero && (s0_from_bonds || PDFRAC_PMB_PER_BOND_S0);
  // the law of this step, whose node state is kept below and in end_step
  if (!compat_pmb)
    step_law = plain_damage_law();
  else if (!pmb_tracking)
    step_law = &pdfrac::damage_law<PmbFrozenCriticalStretch>();
  else
    step_law = track_min_stretch ? &pdfrac::damage_law<PmbUniformCriticalStretch>()
                                 : &pdfrac::damage_law<PmbCriticalStretch>();
  if (step_law->tracks_node_s0) {
    if (atom->nmax > nmax) {
      memory->destroy(s0_new);
      nmax = atom->nmax;
      memory->create(s0_new, nmax, "pair:s0_new");
    }
    for (int i = 0; i < nall; i++) s0_new[i] = -DBL_MAX;
  } else if (step_law->uses_damage) {
    grow_damage_arrays();
    // node damage is stored by local index: after reneighbouring (sorting, migration)
    // it is rebuilt from the bond states before it is used
    if (neighbor->ago == 0) recount_node_damage();
    for (int i = 0; i < nall; i++) intact_now[i] = 0.0;
  }
  contact_found_now = contact != CONTACT_NONE && update_contact_pairs(contact_scan);
  // a fix that changes the box changes the minimum image of the reference positions, from
  // which peri/pmb takes the contact distance at every step
  if (contact != CONTACT_NONE && !contact_box_fixed)
    for (auto &p : contact_pairs) p.d = contact_distance(p.i, p.j);
  // (a threaded variant grows one set per thread before its parallel region)
  grow_partner_rows(1);
  if ((int) no_bonds_before.size() < atom->nlocal) no_bonds_before.resize(atom->nmax, 0);
}

void PairPDBond::end_step(const LoopOutput &total)
{
  energy_broken += total.eng_broken;
  // one collective per step: a node with a non-finite force, and whether a bond broke
  bigint mine[2] = {(bigint) total.nonfinite, total.nbreak > 0 ? 1 : 0}, any[2] = {0, 0};
  MPI_Allreduce(mine, any, 2, MPI_LMP_BIGINT, MPI_MAX, world);
  const bigint bad_any = any[0];
  if (track_broken) gather_broken_forces(any[1] > 0);
  // an unstable run ends here with a reason, not as a silent NaN run
  if (bad_any)
    error->all(FLERR,
               "Pair style pd/bond: non-finite force on atom {} at step {}: the run is "
               "unstable (timestep {:.6g}, stable bound {:.6g})",
               bad_any, update->ntimestep, update->dt, dt_stable);

  if (step_law->tracks_node_s0) {
    // each node's critical stretch for the next step: max over both ends of its bonds
    pdfrac::compat::reverse_comm(comm, this);
    double *s0 = atom->s0;
    // the compute right after the families were built is peri/pmb's setup, when its
    // bonds do not exist yet: s0 stays unset (DBL_MAX), nothing breaks at step 1
    if (!family->fresh && pmb_per_bond) {
      // s0_new holds the largest -s of each node's intact bonds
      double *smin = pdfrac::compat::pmb_node_min_stretch(atom);
      for (int i = 0; i < atom->nlocal; i++)
        smin[i] = s0_new[i] == -DBL_MAX ? -DBL_MAX : -s0_new[i];
      s0_from_bonds = true;
    } else if (!family->fresh && track_min_stretch) {
      const double s00_all = s00[1][1], alpha_all = alpha[1][1];
      for (int i = 0; i < atom->nlocal; i++)
        s0[i] = (s0_new[i] == -DBL_MAX)
                    ? DBL_MAX
                    : PmbUniformCriticalStretch::node_s0(s00_all, alpha_all, s0_new[i]);
      s0_from_bonds = true;
    } else if (!family->fresh) {
      for (int i = 0; i < atom->nlocal; i++) s0[i] = (s0_new[i] == -DBL_MAX) ? DBL_MAX : s0_new[i];
      s0_from_bonds = true;
    }
  } else if (step_law->uses_damage)
    update_node_damage();
  if (compat_pmb && all_alpha_zero) {
    // s0 changes only after a bond broke (or when the bonds appear, after the fresh step)
    s0_track_next = any[1] > 0 || family->fresh;
  }
  family->fresh = false;
}

/* ----------------------------------------------------------------------
   the loop's view of each table entry: 1/r0, c w, the pair's s0 and alpha
------------------------------------------------------------------------- */

void PairPDBond::update_bond_coefficients()
{
  // entry 2k: geometry k of the family's table; 2k + 1: the same for a no-fail bond
  coefs.clear();
  // a fiber bond is one more entry, with the fiber micromodulus and critical stretch
  for (const auto &g : family->geometry_table()) {
    const bool fiber = g.kind == BOND_FIBER;
    const double cw = (fiber ? cfiber : c0)[g.itype][g.jtype] * g.weight;
    const BondCoef e{1.0 / g.r0,
                     cw,
                     cw * uniform_v,
                     (fiber ? s0fiber : s00)[g.itype][g.jtype],
                     fiber ? 0.0 : alpha[g.itype][g.jtype],
                     g.r0,
                     g.weight,
                     false,
                     (unsigned char) g.kind};
    coefs.push_back(e);
    coefs.push_back(e);
    coefs.back().nofail = true;
  }
  coef_version = family->geometry_version();
}

/* ----------------------------------------------------------------------
   choice of the loop: law, geometry storage, dimension, energy/virial
------------------------------------------------------------------------- */

namespace {
// geometry of bond b of node i from the family's table
struct TableGeometry {
  const PairPDBond::BondCoef *coefs;
  const std::uint16_t *const *index;
  typedef const std::uint16_t *Row;    // 2 x table entry + no-fail bit = coefficient entry
  Row row(int i) const { return index[i]; }
  const PairPDBond::BondCoef &get(Row row, int b, int, int) const { return coefs[row[b]]; }
};

// geometry stored per bond (node sets with too many distinct bonds for the table)
struct DirectGeometry {
  const double *const *r0;
  const double *const *weight;
  const unsigned char *const *flags;
  double *const *c[2];     // by bond kind: matrix c0, fiber c0
  double *const *s0[2];    // and critical stretch
  double *const *alpha;    // (fiber bonds: zero)
  const int *type;
  double v;    // the volume of every node, if they are equal
  struct Row {
    const double *r0, *weight;
    const unsigned char *flags;
  };
  Row row(int i) const { return {r0[i], weight[i], flags[i]}; }
  PairPDBond::BondCoef get(const Row &row, int b, int itype, int j) const
  {
    const int jtype = type[j];
    const double r = row.r0[b], w = row.weight[b];
    // the kind selects a table, no branch
    const int kind = (row.flags[b] & FixPDFamily::DIRECT_FIBER) ? 1 : 0;
    const double cij = c[kind][itype][jtype];
    return {1.0 / r,
            cij * w,
            cij * w * v,
            s0[kind][itype][jtype],
            alpha[itype][jtype],
            r,
            w,
            (row.flags[b] & FixPDFamily::DIRECT_NOFAIL) != 0,
            (unsigned char) kind};
  }
};
}    // namespace

// the one place where a registered law becomes its loop (serial and threads alike)
struct PairPDBond::LawLoop {
  PairPDBond *pair;
  int ifrom, ito;
  LoopOutput *out;
  template <class Law> void run() { pair->bond_loop_law<Law>(ifrom, ito, *out); }
};

void PairPDBond::bond_loop(int ifrom, int ito, LoopOutput &out)
{
  LawLoop loop{this, ifrom, ito, &out};
  pdfrac::with_damage_law(*step_law, loop);
}

template <class Law> void PairPDBond::bond_loop_law(int ifrom, int ito, LoopOutput &out)
{
  if (family->table_storage()) {
    const TableGeometry geometry{coefs.data(), family->geometry_index()};
    bond_loop_geometry<Law>(ifrom, ito, out, geometry);
  } else {
    const DirectGeometry geometry{family->direct_r0(),
                                  family->direct_weight(),
                                  family->direct_flags(),
                                  {c0, cfiber},
                                  {s00, s0fiber},
                                  alpha,
                                  atom->type,
                                  uniform_v};
    bond_loop_geometry<Law>(ifrom, ito, out, geometry);
  }
}

template <class Law, class Geometry>
void PairPDBond::bond_loop_geometry(int ifrom, int ito, LoopOutput &out, const Geometry &geometry)
{
  // the common case without branches in the loop: equal volumes, no energy/virial
  if (uniform_volume && !evflag) {
    if (domain->dimension == 2)
      eval<2, Law, Geometry, 0, 1>(ifrom, ito, out, geometry);
    else
      eval<3, Law, Geometry, 0, 1>(ifrom, ito, out, geometry);
  } else if (domain->dimension == 2) {
    if (evflag)
      eval<2, Law, Geometry, 1, 0>(ifrom, ito, out, geometry);
    else
      eval<2, Law, Geometry, 0, 0>(ifrom, ito, out, geometry);
  } else {
    if (evflag)
      eval<3, Law, Geometry, 1, 0>(ifrom, ito, out, geometry);
    else
      eval<3, Law, Geometry, 0, 0>(ifrom, ito, out, geometry);
  }
}

/* ----------------------------------------------------------------------
   the bond loop. Force densities: f_i += c w s V_j e, f_j -= c w s V_i e
   (w: partial volume x kernel shape, e = (x_j - x_i)/r). Energy: W_i gets w omega V_j / 2
   with omega = c s^2 r0 / 2; the virial is that of the bond force times V_i V_j.
   Per node, chunks of intact bonds are gathered (scalar), their stretches and forces
   computed by a vectorised kernel (src/core/bond_kernel.h), and scattered (scalar).
------------------------------------------------------------------------- */

namespace {
// what the gather of one node's chunk reads (set per loop, xi/s0row/vi per node)
struct GatherInput {
  const double *x;
  const tagint *pj;
  const double *phi;       // node damage at the previous step (laws that use it)
  const tagint *tag;       // node IDs
  const double *values;    // the law's values
  const double *vfrac;
  double xi, yi, zi;
  int i, itype;
  // the node state a law's threshold may ask for
  double damage(int n) const { return phi[n]; }
  std::uint64_t id(int n) const { return (std::uint64_t) tag[n]; }
};

// gather and scatter are functions of their own: inlined into the node loop, the
// accumulators of the scatter were spilled to the stack (a chain through memory per bond)
template <int DIM, class Law, class Geometry, int UNIFORM>
PDFRAC_NOINLINE int gather_chunk(const GatherInput &in, const Geometry &geometry,
                                 const typename Geometry::Row &row, int b0, int b1,
                                 pdfrac::BondChunk &__restrict ch, double *__restrict vj)
{
  const double *__restrict const x = in.x;
  const tagint *__restrict const pj = in.pj;
  const double xi = in.xi, yi = in.yi, zi = in.zi;
  int m = 0;
  for (int b = b0; b < b1; b++) {
    const int j = (int) pj[b];
    const long o = 3 * (long) j;
    const PairPDBond::BondCoef &e = geometry.get(row, b, in.itype, j);
    ch.dx[m] = x[o] - xi;
    ch.dy[m] = x[o + 1] - yi;
    if (DIM == 3) ch.dz[m] = x[o + 2] - zi;
    ch.inv_r0[m] = e.inv_r0;
    ch.coef[m] = UNIFORM ? e.coef_v : e.coef;
    // (peri/pmb order: one threshold for the node's row, given to the kernel)
    if (Law::breaks_before_force) {
      // (computed for every bond, so that what it reads of the node and the law's values
      // can be read once before the loop)
      const double threshold = Law::threshold(in.values, e.s0, in, in.i, j, e.kind);
      ch.s0[m] = e.nofail ? pdfrac::BondChunk::kNever : threshold;
    }
    if (Law::tracks_node_s0 && !Law::tracks_min_stretch) {
      ch.s00[m] = e.s0;
      ch.alpha[m] = e.alpha;
    }
    if (!UNIFORM) vj[m] = in.vfrac[j];
    m++;
  }
  return m;
}

// f_i += F, f_j -= F for the chunk's bonds pj (times the other node's volume unless the
// volumes are in the coefficients); returns the sum for node i in fi. The partners' side
// goes to their rows of four in acc (force, and in lane 3 the running max that sets the
// next s0 when TRACK): one cache line per partner, where f and a separate array of s0 take
// two. TRACK (peri/pmb with alpha): each node's next s0 is the max of s00 - alpha s over
// both ends of its bonds (1), or, with one s00 and alpha for all bonds, the max of -s that
// sets it (2)
template <int DIM, int UNIFORM, int TRACK>
PDFRAC_NOINLINE void scatter_chunk(int m, const pdfrac::BondChunk &__restrict ch,
                                   const tagint *__restrict pj, const double *__restrict vj,
                                   double vi, double *__restrict acc, double *__restrict fi,
                                   double *__restrict s0next_i)
{
  double sx = 0.0, sy = 0.0, sz = 0.0, smax = TRACK ? *s0next_i : 0.0;
  for (int q = 0; q < m; q++) {
    double *__restrict const aj = acc + 4 * (long) pj[q];
    const double wi = UNIFORM ? 1.0 : vj[q], wj = UNIFORM ? 1.0 : vi;
    sx += ch.fx[q] * wi;
    sy += ch.fy[q] * wi;
    aj[0] -= ch.fx[q] * wj;
    aj[1] -= ch.fy[q] * wj;
    if (DIM == 3) {
      sz += ch.fz[q] * wi;
      aj[2] -= ch.fz[q] * wj;
    }
    if (TRACK) {
      const double cand =
          TRACK == 2 ? -ch.stretch[q]
                     : PmbCriticalStretch::node_s0_candidate(ch.s00[q], ch.alpha[q], ch.stretch[q]);
      smax = MAX(smax, cand);
      aj[3] = MAX(aj[3], cand);
    }
  }
  fi[0] += sx;
  fi[1] += sy;
  fi[2] += sz;
  if (TRACK) *s0next_i = smax;
}
}    // namespace

template <int DIM, class Law, class Geometry, int EVFLAG, int UNIFORM>
void PairPDBond::eval(int ifrom, int ito, LoopOutput &out, const Geometry &geometry)
{
  constexpr int K = pdfrac::BondChunk::kSize;
  constexpr bool kTracksS0 = Law::tracks_node_s0;
  constexpr bool kPmbOrder = !Law::breaks_before_force;
  // the law's test after the force (peri/pmb's order; never called for the other laws)
  typedef typename std::conditional<kPmbOrder, Law, PmbCriticalStretch>::type AfterForce;
  const double *__restrict const x = atom->x[0];
  double *__restrict const f = out.f[0];
  const double *__restrict const vfrac = atom->vfrac;
  const double *__restrict const s0node = atom->s0;
  const int *const type = atom->type;
  const int *const nbond = family->nbond;
  const tagint *const *const partner = family->partner;
  const bool may_break_pmb = !family->fresh;
  // UNIFORM: the volumes are equal and in the coefficients; otherwise the loop may still
  // find them equal (with energy/virial) and fold them the same way
  const bool uniform = UNIFORM || uniform_volume;
  const bool s00_threshold = threshold_is_s00;
  double *__restrict const s0next = out.s0next;
  double *__restrict const intact = out.intact;

  // the partners' sums, in rows of four per node (see scatter_chunk), folded in at the end
  const int nall = atom->nlocal + atom->nghost;
  double *__restrict const acc = out.partner;
  const int rows_first = out.rows_first, rows_last = out.rows_last >= 0 ? out.rows_last : nall;
  for (int j = rows_first; j < rows_last; j++) {
    acc[4 * j] = acc[4 * j + 1] = acc[4 * j + 2] = 0.0;
    acc[4 * j + 3] = kTracksS0 ? s0next[j] : 0.0;
  }
  // each row's bonds [first_of[i], end_of[i]): all of them, or a thread's part
  const int *__restrict const first_of = out.first_of ? out.first_of : no_bonds_before.data();
  const int *__restrict const end_of = out.end_of ? out.end_of : nbond;
  GatherInput gin;
  gin.x = x;
  gin.phi = node_damage;
  gin.tag = atom->tag;
  gin.values = damage_values;
  gin.vfrac = vfrac;
  // peri/pmb order with node s0: the kernel tests the bonds of node i against
  // min(s0_i, smallest s0 of any node), below which none of them can break; the few above
  // are tested against min(s0_i, s0_j) (and for no-fail) here
  const bool exact_s0_later = kPmbOrder && may_break_pmb && !s00_threshold;
  // the per-bond rule (LAMMPS 4 Jul 2026 on, type-dependent s00 or alpha): the bonds of i
  // break only above s00_min - alpha_max max(0, smin_i, largest smin of any node)
  const bool per_bond = exact_s0_later && pmb_per_bond;
  const double *__restrict const sminnode =
      per_bond ? pdfrac::compat::pmb_node_min_stretch(atom) : nullptr;
  double s0_floor = DBL_MAX, smin_ceiling = 0.0;
  if (per_bond) {
    for (int j = 0; j < nall; j++) smin_ceiling = MAX(smin_ceiling, sminnode[j]);
  } else if (exact_s0_later) {
    // four running minima: one would wait for each comparison before the next
    double m[4] = {DBL_MAX, DBL_MAX, DBL_MAX, DBL_MAX};
    int j = 0;
    for (; j + 3 < nall; j += 4)
      for (int k = 0; k < 4; k++) m[k] = MIN(m[k], s0node[j + k]);
    for (; j < nall; j++) m[0] = MIN(m[0], s0node[j]);
    s0_floor = MIN(MIN(m[0], m[1]), MIN(m[2], m[3]));
  }
  // (compat pmb has no fiber bonds: with s00_threshold every bond's s0 is s00)
  const double s0_uniform = s00[1][1];
  pdfrac::BondChunk ch;
  ch.clear();
  std::vector<int> gone_buffer(MAX(family->maxbond, 1));
  int *const gone_bonds = gone_buffer.data();
  int ngone = 0;
  double vj[K];
  double eng = 0.0;
  double vir[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  bigint nbreak = 0;
  double eng_broken = 0.0;

  const int *const rows = out.rows;
  for (int k = ifrom; k < ito; k++) {
    const int i = rows ? rows[k] : k;
    const int first = first_of[i], n = end_of[i];
    if (n == first) continue;
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = DIM == 3 ? x[3 * i + 2] : 0.0;
    const double vi = vfrac[i];
    const int itype = type[i];
    const tagint *__restrict const pj = partner[i];
    const typename Geometry::Row grow = geometry.row(i);
    const double s0i = kPmbOrder ? s0node[i] : 0.0;
    double fi[3] = {0.0, 0.0, 0.0};
    double s0next_i = kTracksS0 ? acc[4 * i + 3] : 0.0;
    double intact_i = 0.0;
    gin.pj = pj;
    gin.xi = xi;
    gin.yi = yi;
    gin.zi = zi;
    const double smin_i = per_bond ? sminnode[i] : 0.0;
    const double s0row = !may_break_pmb  ? pdfrac::BondChunk::kNever
                         : s00_threshold ? s0_uniform
                         : per_bond      ? pmb_s00_min - pmb_alpha_max * MAX(smin_i, smin_ceiling)
                                         : MIN(s0i, s0_floor);
    gin.i = i;
    gin.itype = itype;

    for (int b0 = first; b0 < n; b0 += K) {
      const int b1 = MIN(b0 + K, n);
      const int m = uniform
                        ? gather_chunk<DIM, Law, Geometry, 1>(gin, geometry, grow, b0, b1, ch, vj)
                        : gather_chunk<DIM, Law, Geometry, 0>(gin, geometry, grow, b0, b1, ch, vj);
      if (m == 0) continue;

      // stretch and force: the vectorised kernel
      const int m8 = ch.padded(m);
      // (peri/pmb order: the bonds that may break)
      const int nb = Law::breaks_before_force ? pdfrac::chunk_critical_stretch(m8, ch)
                                              : pdfrac::chunk_pmb_stretch(m8, ch, s0row);

      constexpr int kTrack = kTracksS0 ? (Law::tracks_min_stretch ? 2 : 1) : 0;
      if (uniform)
        scatter_chunk<DIM, 1, kTrack>(m, ch, pj + b0, vj, vi, acc, fi, &s0next_i);
      else
        scatter_chunk<DIM, 0, kTrack>(m, ch, pj + b0, vj, vi, acc, fi, &s0next_i);

      // bookkeeping that only some laws and steps need
      if (Law::uses_damage || EVFLAG || nb) {
        for (int q = 0; q < m; q++) {
          const int b = b0 + q;
          const int j = (int) pj[b];
          const double s = ch.stretch[q];
          const PairPDBond::BondCoef &e = geometry.get(grow, b, itype, j);
          const bool over = kPmbOrder ? s > s0row && !e.nofail &&
                                            (!exact_s0_later ||
                                             (per_bond ? AfterForce::breaks_per_bond(
                                                             s, e.s0, e.alpha, smin_i, sminnode[j])
                                                       : AfterForce::breaks(s, s0i, s0node[j])))
                                      : Law::breaks(s, ch.s0[q]);
          nbreak += over ? 1 : 0;
          const double vjq = uniform ? vi : vj[q];
          if (over) {
            gone_bonds[ngone++] = b;
            eng_broken += 0.5 * e.coef * s * s * e.r0 * vi * vjq;
            if (out.broken_events) {
              // force densities c w s V e_ij on i, the opposite with V_i on j, e_ij toward j
              const double *xj = x + 3 * j;
              const double d[3] = {xj[0] - xi, xj[1] - yi, DIM == 3 ? xj[2] - zi : 0.0};
              const double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
              const double a = r > 0.0 ? e.coef * s / r : 0.0;
              const double ev[8] = {(double) i,     (double) j,     a * vjq * d[0], a * vjq * d[1],
                                    a * vjq * d[2], -a * vi * d[0], -a * vi * d[1], -a * vi * d[2]};
              out.broken_events->insert(out.broken_events->end(), ev, ev + 8);
            }
          }
          const bool gone = Law::breaks_before_force && over;    // carries no force
          if (Law::uses_damage && !gone) {
            intact_i += e.weight * vjq;
            intact[j] += e.weight * vi;
          }
          if (EVFLAG && !gone) {
            const double omega_half = 0.25 * e.coef * s * s * e.r0;    // per unit volume
            if (eflag_global) eng += omega_half * (vjq + vi);
            if (eflag_atom) {
              out.eatom[i] += omega_half * vjq;
              out.eatom[j] += omega_half * vi;
            }
            if (vflag_either) {
              // fx = del coef s / r (times V when uniform): the pair force is fx V_i V_j
              const double scale = -(uniform ? vi : vi * vjq);
              const double fxq = ch.fx[q] * scale, fyq = ch.fy[q] * scale;
              const double fzq = DIM == 3 ? ch.fz[q] * scale : 0.0;
              const double dxq = ch.dx[q], dyq = ch.dy[q], dzq = DIM == 3 ? ch.dz[q] : 0.0;
              const double v[6] = {dxq * fxq, dyq * fyq, dzq * fzq,
                                   dxq * fyq, dxq * fzq, dyq * fzq};
              if (vflag_global)
                for (int k = 0; k < 6; k++) vir[k] += v[k];
              if (vflag_atom)
                for (int k = 0; k < 6; k++) {
                  out.vatom[i][k] += 0.5 * v[k];
                  out.vatom[j][k] += 0.5 * v[k];
                }
            }
          }
        }
      }
    }
    // broken bonds leave the row once all of it was seen
    if (ngone) {
      if (out.broken_later)
        for (int k = 0; k < ngone; k++) out.broken_later->emplace_back(i, gone_bonds[k]);
      else
        family->remove_bonds(i, gone_bonds, ngone);
      ngone = 0;
    }
    if (kTracksS0) acc[4 * i + 3] = MAX(acc[4 * i + 3], s0next_i);
    if (Law::uses_damage) intact[i] += intact_i;
    f[3 * i] += fi[0];
    f[3 * i + 1] += fi[1];
    if (DIM == 3) f[3 * i + 2] += fi[2];
    if (!std::isfinite(fi[0] + fi[1] + fi[2]) && !out.nonfinite) out.nonfinite = atom->tag[i];
  }
  for (int j = rows_first; j < rows_last; j++) {
    f[3 * j] += acc[4 * j];
    f[3 * j + 1] += acc[4 * j + 1];
    if (DIM == 3) f[3 * j + 2] += acc[4 * j + 2];
    if (kTracksS0) s0next[j] = acc[4 * j + 3];
  }
  out.eng += eng;
  for (int k = 0; k < 6; k++) out.virial[k] += vir[k];
  out.nbreak += nbreak;
  out.eng_broken += eng_broken;
}

/* ----------------------------------------------------------------------
   damage of every node after this step's breaking, for the next step's thresholds
------------------------------------------------------------------------- */

void PairPDBond::grow_damage_arrays()
{
  if (atom->nmax <= nmax_damage) return;
  // grown, not re-created: the damage of the previous step must survive
  memory->grow(node_damage, atom->nmax, "pair:node_damage");
  memory->grow(intact_now, atom->nmax, "pair:intact_now");
  for (int i = nmax_damage; i < atom->nmax; i++) node_damage[i] = 0.0;
  nmax_damage = atom->nmax;
}

void PairPDBond::recount_node_damage()
{
  family->sum_over_bonds(intact_now, [&](int i, int, int b) { return family->weight(i, b); });
  finish_node_damage();
}

// this step's intact family volumes, summed in the bond loop, to damage on every node
void PairPDBond::update_node_damage()
{
  family->reverse_sum_array(intact_now);
  finish_node_damage();
}

void PairPDBond::finish_node_damage()
{
  const double *v0 = family->vfamily0;
  for (int i = 0; i < atom->nlocal; i++)
    node_damage[i] = v0[i] > 0.0 ? 1.0 - intact_now[i] / v0[i] : 0.0;
  family->forward_array(node_damage, 1);
}

// peri/pmb mode: each node's next critical stretch is the max over both ends of its bonds
int PairPDBond::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  if (reverse_broken) {
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 3; k++) buf[m++] = broken_f[3 * (size_t) i + k];
    return m;
  }
  for (int i = first; i < first + n; i++) buf[m++] = s0_new[i];
  return m;
}

void PairPDBond::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (reverse_broken) {
    for (int k = 0; k < n; k++)
      for (int c = 0; c < 3; c++) broken_f[3 * (size_t) list[k] + c] += buf[3 * k + c];
    return;
  }
  for (int k = 0; k < n; k++) s0_new[list[k]] = MAX(s0_new[list[k]], buf[k]);
}

// the force densities of the bonds that broke in this step, summed onto their owned nodes
// (any_broke: on some rank, the same on all)
void PairPDBond::gather_broken_forces(bool any_broke)
{
  broke_now = any_broke;
  if (!any_broke) {
    broken_events.clear();
    return;
  }
  const size_t nall = (size_t) atom->nlocal + atom->nghost;
  broken_f.assign(3 * MAX(nall, (size_t) atom->nmax), 0.0);
  for (size_t e = 0; e + 8 <= broken_events.size(); e += 8) {
    const size_t i = (size_t) broken_events[e], j = (size_t) broken_events[e + 1];
    for (int k = 0; k < 3; k++) {
      broken_f[3 * i + k] += broken_events[e + 2 + k];
      broken_f[3 * j + k] += broken_events[e + 5 + k];
    }
  }
  broken_events.clear();
  reverse_broken = true;
  pdfrac::compat::reverse_comm(comm, this);
  reverse_broken = false;
}
