/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond, one step: the bond loop, its bookkeeping and node damage
------------------------------------------------------------------------- */

#include "pair_pd_bond.h"

#include "atom.h"
#include "comm.h"
#include "core/bond_kernel.h"
#include "core/bond_loop.h"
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

static_assert(pdfrac::DirectGeometry::kNofail == FixPDFamily::DIRECT_NOFAIL &&
                  pdfrac::DirectGeometry::kFiber == FixPDFamily::DIRECT_FIBER,
              "the bond loop reads the family's flags");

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
  // stencil yes: the lattice's bonds first, then the rows' other bonds
  stencil_step(out);
  bond_loop(0, atom->nlocal, out);
  out.end_of = nullptr;
  contact_loop(0, (int) contact_pairs.size(), out);
  eng_vdwl += out.eng;
  for (int k = 0; k < 6; k++) virial[k] += out.virial[k];
  end_step(out);
}

PairPDBond::LoopOutput PairPDBond::serial_output()
{
  LoopOutput out = PairPD::serial_output();
  out.s0next = s0_new;
  return out;
}

void PairPDBond::begin_step(bool contact_scan)
{
  // a run without setup ('run N pre no') finds the partners as IDs (the stencil's second
  // parts may keep theirs: stencil_step makes them local if the rows read them)
  if (!family->local_indices()) family->ensure_local();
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
  // the nodes' horizons: they change only with the atoms' order and ghosts (reneighbouring)
  if (graded && (neighbor->ago == 0 || (int) graded_nodes.size() < nall)) refresh_graded_nodes();
  begin_contact_step(contact_scan);
  // (a threaded variant grows one set per thread before its parallel region)
  grow_partner_rows(1);
  if ((int) no_bonds_before.size() < atom->nlocal) no_bonds_before.resize(atom->nmax, 0);
}

void PairPDBond::refresh_graded_nodes()
{
  const int nall = atom->nlocal + atom->nghost;
  const double *h = node_horizons();
  graded_nodes.resize(MAX(nall, 1));
  for (int i = 0; i < nall; i++) graded_nodes[i] = {h[i], atom->vfrac[i], atom->type[i]};
}

void PairPDBond::end_step(const LoopOutput &total)
{
  const bool any_broke = check_step(total);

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
    s0_track_next = any_broke || family->fresh;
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
  // graded sets: the entries know the partner's volume and the breaking horizon (not in
  // tables of older restart files), unless a set command changed them since
  const bool knew = graded_table;
  graded_table = graded && family->table_storage() && family->table_partner_signature() != 0 &&
                 family->table_partner_signature() == family->partner_signature();
  for (const auto &g : family->geometry_table())
    if (!(g.hbreak > 0.0 && g.vj > 0.0)) graded_table = false;
  if (knew && !graded_table && graded && comm->me == 0)
    utils::logmesg(lmp, "pd/bond: node volumes or horizons changed since the bonds were built: "
                        "the bonds read them from the nodes\n");
  // a fiber bond is one more entry, with the fiber micromodulus and critical stretch
  for (const auto &g : family->geometry_table()) {
    const bool fiber = g.kind == BOND_FIBER;
    const double cw = (fiber ? cfiber : c0)[g.itype][g.jtype] * g.weight;
    double s0 = (fiber ? s0fiber : s00)[g.itype][g.jtype];
    // (the factor of pdfrac::GradedGeometry, computed once per entry)
    if (graded_table) s0 *= sqrt(delta[g.itype][g.jtype] / g.hbreak);
    const BondCoef e{
        1.0 / g.r0, cw,    cw * uniform_v,         s0,  fiber ? 0.0 : alpha[g.itype][g.jtype], g.r0,
        g.weight,   false, (unsigned char) g.kind, g.vj};
    coefs.push_back(e);
    coefs.push_back(e);
    coefs.back().nofail = true;
  }
  coef_version = family->geometry_version();
}

/* ----------------------------------------------------------------------
   choice of the loop: law, geometry storage, dimension, energy/virial
------------------------------------------------------------------------- */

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
  if (family->table_storage() && graded_table) {
    pdfrac::GradedTableGeometry geometry;
    geometry.coefs = coefs.data();
    geometry.index = family->geometry_index();
    bond_loop_geometry<Law>(ifrom, ito, out, geometry);
  } else if (family->table_storage()) {
    const pdfrac::TableGeometry geometry{coefs.data(), family->geometry_index()};
    bond_loop_graded<Law>(ifrom, ito, out, geometry);
  } else {
    const pdfrac::DirectGeometry geometry{family->direct_r0(),
                                          family->direct_weight(),
                                          family->direct_flags(),
                                          {c0, cfiber},
                                          {s00, s0fiber},
                                          alpha,
                                          atom->type,
                                          uniform_v};
    bond_loop_graded<Law>(ifrom, ito, out, geometry);
  }
}

// a graded set's bonds break at the critical stretch of their own horizons
template <class Law, class Geometry>
void PairPDBond::bond_loop_graded(int ifrom, int ito, LoopOutput &out, const Geometry &geometry)
{
  if (!graded) {
    bond_loop_geometry<Law>(ifrom, ito, out, geometry);
    return;
  }
  const pdfrac::GradedGeometry<Geometry> graded_geometry{geometry, graded_nodes.data(), delta,
                                                         horizon_rule};
  bond_loop_geometry<Law>(ifrom, ito, out, graded_geometry);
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
   the bond loop of core/bond_loop.h on this rank's nodes and rows, with the bond-based
   force law
------------------------------------------------------------------------- */

template <int DIM, class Law, class Geometry, int EVFLAG, int UNIFORM>
void PairPDBond::eval(int ifrom, int ito, LoopOutput &out, const Geometry &geometry)
{
  pdfrac::BondLoopInput<tagint> in;
  in.x = atom->x[0];
  in.vfrac = atom->vfrac;
  in.s0node = atom->s0;
  in.type = atom->type;
  in.tag = atom->tag;
  in.nall = atom->nlocal + atom->nghost;
  in.nbond = family->nbond;
  in.partner = family->partner;
  in.no_bonds_before = no_bonds_before.data();
  in.maxbond = family->maxbond;
  in.node_damage = node_damage;
  in.damage_values = damage_values;
  in.may_break_pmb = !family->fresh;
  in.threshold_is_s00 = threshold_is_s00;
  in.pmb_per_bond = pmb_per_bond;
  // (compat pmb has no fiber bonds: with threshold_is_s00 every bond's s0 is s00)
  in.s0_uniform = s00[1][1];
  in.pmb_s00_min = pmb_s00_min;
  in.pmb_alpha_max = pmb_alpha_max;
  in.smin = pmb_per_bond ? pdfrac::compat::pmb_node_min_stretch(atom) : nullptr;
  in.uniform_volume = uniform_volume;
  in.eflag_global = eflag_global != 0;
  in.eflag_atom = eflag_atom != 0;
  in.vflag_global = vflag_global != 0;
  in.vflag_atom = vflag_atom != 0;
  in.vflag_either = vflag_either != 0;
  FixPDFamily *const rows = family;
  // (stencil yes: each row's two parts stay apart; a bond of a second part that breaks in a
  // step of the rows alone leaves the stencil too)
  int *const split = stencil_row_split();
  PairPDBond *const pair = this;
  pdfrac::run_bond_loop<DIM, Law, pdfrac::LinearBondForce, Geometry, EVFLAG, UNIFORM>(
      in, ifrom, ito, out, geometry, [rows, split, pair](int i, const int *bonds, int n) {
        if (!split) {
          rows->remove_bonds(i, bonds, n);
          return;
        }
        for (int k = 0; k < n; k++)
          if (bonds[k] >= split[i]) pair->stencil_forget(i, (int) rows->partner[i][bonds[k]]);
        rows->remove_bonds(i, bonds, n, &split[i]);
      });
}

// peri/pmb mode: each node's next critical stretch is the max over both ends of its bonds
int PairPDBond::pack_reverse_own(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) buf[m++] = s0_new[i];
  return m;
}

void PairPDBond::unpack_reverse_own(int n, int *list, double *buf)
{
  for (int k = 0; k < n; k++) s0_new[list[k]] = MAX(s0_new[list[k]], buf[k]);
}
