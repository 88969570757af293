/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/lps, one step: the two loops of core/lps_loop.h on this rank's
   rows, the ghost communication between them, bond breaking in either order (Silling's
   before the force; peri/lps's after it, with its node critical stretch), the contact
   forces, and the elastic energy the ledger asks for.
------------------------------------------------------------------------- */

#include "pair_pd_lps.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "memory.h"
#include "neighbor.h"
#include "pdfrac_compat.h"

#include <cfloat>
#include <cmath>

using namespace LAMMPS_NS;

/* ----------------------------------------------------------------------
   the constants of a bond: per table entry, or made per bond (direct storage)
------------------------------------------------------------------------- */

pdfrac::LpsBondCoef PairPDLPS::bond_coef(int itype, int jtype, double r0, double weight,
                                         bool nofail) const
{
  const double omega = influence->value(r0, delta[itype][jtype]);
  // compat lps: each end with the moduli of its own type, as peri/lps
  const pdfrac::LpsModuli &mi = compat_lps ? moduli_of(itype, itype) : moduli_of(itype, jtype);
  const pdfrac::LpsModuli &mj = compat_lps ? moduli_of(jtype, jtype) : moduli_of(itype, jtype);
  pdfrac::LpsBondCoef c;
  c.r0 = r0;
  c.weight = weight;
  c.dilatation = omega * r0 * weight;
  c.force = omega * weight;
  c.a_i = pdfrac::lps_dilatation_coefficient(mi) * r0;
  c.a_j = pdfrac::lps_dilatation_coefficient(mj) * r0;
  c.b_i = pdfrac::lps_deviatoric_coefficient(mi);
  c.b_j = pdfrac::lps_deviatoric_coefficient(mj);
  c.e_crit = nofail ? DBL_MAX : s00[itype][jtype] * r0;
  c.s00 = s00[itype][jtype];
  c.alpha = alpha[itype][jtype];
  c.r0_over_d = r0 / mi.dimension;
  c.nofail = nofail;
  return c;
}

void PairPDLPS::update_bond_coefficients()
{
  coefs.clear();
  for (const auto &g : family->geometry_table()) {
    coefs.push_back(bond_coef(g.itype, g.jtype, g.r0, g.weight, false));
    coefs.push_back(bond_coef(g.itype, g.jtype, g.r0, g.weight, true));
  }
  coef_version = family->geometry_version();
}

// node sets with more distinct bonds than the table holds: the constants per bond
struct PairPDLPS::DirectGeometry {
  const PairPDLPS *pair;
  const double *const *r0;
  const double *const *weight;
  const unsigned char *const *flags;
  const tagint *const *partner;
  const int *type;
  pdfrac::LpsBondCoef get(int i, int b) const
  {
    const bool nofail = (flags[i][b] & FixPDFamily::DIRECT_NOFAIL) != 0;
    return pair->bond_coef(type[i], type[partner[i][b]], r0[i][b], weight[i][b], nofail);
  }
};

// compat lps on a periodic box whose size changed after the bonds were made: peri/lps
// takes each bond's omega from x0_i - x0_j in the minimum image of the current box
template <class Base> struct PairPDLPS::PeriImageGeometry {
  Base base;
  const PairPDLPS *pair;
  double *const *x0;
  const tagint *const *partner;
  const int *type;
  pdfrac::LpsBondCoef get(int i, int b) const
  {
    pdfrac::LpsBondCoef c = base.get(i, b);
    const int j = (int) partner[i][b];
    double d[3] = {x0[i][0] - x0[j][0], x0[i][1] - x0[j][1], x0[i][2] - x0[j][2]};
    pdfrac::compat::minimum_image(pair->domain, d[0], d[1], d[2]);
    const double xi = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double omega = pair->influence->value(xi, pair->delta[type[i]][type[j]]);
    c.dilatation = omega * c.r0 * c.weight;
    c.force = omega * c.weight;
    return c;
  }
};

bool PairPDLPS::box_changed_since_build()
{
  if (coef_box_version != family->geometry_version()) {
    for (int d = 0; d < 3; d++) build_prd[d] = domain->prd[d];
    coef_box_version = family->geometry_version();
  }
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  return compat_lps && periodic &&
         (build_prd[0] != domain->prd[0] || build_prd[1] != domain->prd[1] ||
          build_prd[2] != domain->prd[2]);
}

template <class Visit> void PairPDLPS::with_geometry(Visit visit)
{
  if (family->table_storage()) {
    const pdfrac::LpsTableGeometry table{coefs.data(), family->geometry_index()};
    if (image_geometry)
      visit(PeriImageGeometry<pdfrac::LpsTableGeometry>{table, this, atom->x0, family->partner,
                                                        atom->type});
    else
      visit(table);
  } else {
    const DirectGeometry direct{this,
                                family->direct_r0(),
                                family->direct_weight(),
                                family->direct_flags(),
                                family->partner,
                                atom->type};
    if (image_geometry)
      visit(PeriImageGeometry<DirectGeometry>{direct, this, atom->x0, family->partner, atom->type});
    else
      visit(direct);
  }
}

// the geometry of this step, settled before any loop (threads only read it)
void PairPDLPS::prepare_geometry()
{
  image_geometry = box_changed_since_build();
  if (family->table_storage() && coef_version != family->geometry_version())
    update_bond_coefficients();
}

pdfrac::LpsLoopInput<tagint> PairPDLPS::loop_input() const
{
  return {atom->x[0], atom->vfrac, family->nbond, family->partner};
}

/* ----------------------------------------------------------------------
   the two loops on the rows [ifrom, ito), whose bonds are bond_length[k0...]: the serial
   step runs them on all rows, the threaded one on each thread's share
------------------------------------------------------------------------- */

struct PairPDLPS::DilatationRows {
  PairPDLPS *pair;
  int ifrom, ito;
  std::size_t k0;
  double *sum;
  std::vector<std::pair<int, int>> *broken;
  bool breaks_first;
  template <class Geometry> void operator()(const Geometry &geometry) const
  {
    using pdfrac::LpsBreakOrder;
    const auto in = pair->loop_input();
    double *length = pair->bond_length.data();
    if (breaks_first)
      pdfrac::lps_dilatation_loop<LpsBreakOrder::BeforeForce>(in, geometry, ifrom, ito, k0, length,
                                                              sum, *broken);
    else
      pdfrac::lps_dilatation_loop<LpsBreakOrder::AfterForce>(in, geometry, ifrom, ito, k0, length,
                                                             sum, *broken);
  }
};

void PairPDLPS::dilatation_rows(const RowShare &rows, double *sum,
                                std::vector<std::pair<int, int>> &broken, bool breaking)
{
  with_geometry(
      DilatationRows{this, rows.ifrom, rows.ito, rows.k0, sum, &broken, breaking && !compat_lps});
}

struct PairPDLPS::ForceRows {
  PairPDLPS *pair;
  RowShare rows;
  pdfrac::LpsLoopOutput *lout;
  bool evflag_now;
  pdfrac::LpsPeriTracking tracking;
  const pdfrac::LpsPeriBreaking *peri;
  template <class Geometry> void operator()(const Geometry &geometry) const
  {
    using pdfrac::LpsBreakOrder;
    using pdfrac::LpsPeriTracking;
    if (!pair->compat_lps)
      run<LpsBreakOrder::BeforeForce, LpsPeriTracking::None>(geometry);
    else if (tracking == LpsPeriTracking::Full)
      run<LpsBreakOrder::AfterForce, LpsPeriTracking::Full>(geometry);
    else if (tracking == LpsPeriTracking::Uniform)
      run<LpsBreakOrder::AfterForce, LpsPeriTracking::Uniform>(geometry);
    else
      run<LpsBreakOrder::AfterForce, LpsPeriTracking::None>(geometry);
  }
  template <pdfrac::LpsBreakOrder ORDER, pdfrac::LpsPeriTracking PERI, class Geometry>
  void run(const Geometry &geometry) const
  {
    const auto in = pair->loop_input();
    const pdfrac::LpsNodeState node{pair->node_u.data(), pair->node_v.data(), pair->theta};
    const double *length = pair->bond_length.data();
    if (evflag_now)
      pdfrac::lps_force_loop<ORDER, 1, PERI>(in, geometry, rows.ifrom, rows.ito, rows.k0, length,
                                             node, peri, *lout);
    else
      pdfrac::lps_force_loop<ORDER, 0, PERI>(in, geometry, rows.ifrom, rows.ito, rows.k0, length,
                                             node, peri, *lout);
  }
};

void PairPDLPS::force_rows(const RowShare &rows, pdfrac::LpsLoopOutput &lout, bool evflag_now,
                           pdfrac::LpsPeriTracking tracking, const pdfrac::LpsPeriBreaking *peri)
{
  with_geometry(ForceRows{this, rows, &lout, evflag_now, tracking, peri});
}

/* ---------------------------------------------------------------------- */

void PairPDLPS::setup()
{
  find_uniform_volume();
  setup_stable_step();
  check_timestep();
}

void PairPDLPS::grow_node_arrays()
{
  if (atom->nmax <= nmax_theta) return;
  memory->destroy(theta);
  nmax_theta = atom->nmax;
  memory->create(theta, nmax_theta, "pair:theta");
  node_u.resize(nmax_theta);
  node_v.resize(nmax_theta);
}

/* ----------------------------------------------------------------------
   one step: the bonds that break before they carry force (Silling's order), the
   dilatation theta_i = (d / m_i) sum_j omega |xi| e V_j w over the intact bonds, the bond
   forces V_i V_j w (t_ij + t_ji) along each bond, the bonds that break after their force
   (compat lps), then contact
------------------------------------------------------------------------- */

void PairPDLPS::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  LoopOutput out = begin_step();
  const RowShare all{0, atom->nlocal, 0};
  dilatation_rows(all, theta, broken_now, true);
  finish_dilatation();
  pdfrac::LpsLoopOutput lout = loop_output(eatom, vatom);
  if (eflag_either) tally_dilatation_energy(lout);
  const pdfrac::LpsPeriTracking tracking = begin_force_rows();
  force_rows(all, lout, evflag != 0, tracking, &peri_state);
  end_force_rows(tracking);
  end_step(out, lout);
}

// what every step does first: local partners, node arrays, contact pairs, this step's
// geometry and a length slot per stored bond
PairPDLPS::LoopOutput PairPDLPS::begin_step()
{
  family->ensure_local();
  grow_node_arrays();
  begin_contact_step(true);
  grow_partner_rows(1);
  prepare_geometry();
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  row_first_bond.resize(nlocal + 1);
  row_first_bond[0] = 0;
  for (int i = 0; i < nlocal; i++) row_first_bond[i + 1] = row_first_bond[i] + family->nbond[i];
  bond_length.resize(row_first_bond[nlocal]);
  broken_now.clear();
  for (int i = 0; i < nall; i++) theta[i] = 0.0;
  return serial_output();
}

pdfrac::LpsLoopOutput PairPDLPS::loop_output(double *eatom_out, double **vatom_out)
{
  pdfrac::LpsLoopOutput lout;
  lout.f = atom->f[0];
  lout.eatom = eatom_out;
  lout.vatom = vatom_out;
  lout.eflag_global = eflag_global != 0;
  lout.eflag_atom = eflag_atom != 0;
  lout.vflag_global = vflag_global != 0;
  lout.vflag_atom = vflag_atom != 0;
  // peri/lps tallies half of each bond end's deviatoric energy (its pe, not W)
  lout.energy_share = compat_lps ? 0.5 : 1.0;
  lout.broken = &broken_now;
  return lout;
}

// the bonds that broke leave their rows, then contact and the step's checks
void PairPDLPS::end_step(LoopOutput &out, const pdfrac::LpsLoopOutput &lout)
{
  out.eng += lout.eng;
  for (int k = 0; k < 6; k++) out.virial[k] += lout.virial[k];
  if (lout.nonfinite_row >= 0 && !out.nonfinite)
    out.nonfinite = (std::int64_t) atom->tag[lout.nonfinite_row];
  out.nbreak = (std::int64_t) broken_now.size();
  remove_broken_bonds();
  contact_loop(0, (int) contact_pairs.size(), out);
  eng_vdwl += out.eng;
  for (int k = 0; k < 6; k++) virial[k] += out.virial[k];
  check_step(out);
  family->fresh = false;
}

// the sums of the ghosts to their owners, theta of each local node, then theta and m to
// the ghosts, and theta / m and 1 / m of every node
void PairPDLPS::finish_dilatation()
{
  double *m = family->family_sum0_mutable();
  if (!m) error->all(FLERR, "Pair style {}: the families hold no weighted volumes", style);
  family->reverse_sum_array(theta);
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++)
    theta[i] = compat_lps
                   ? pdfrac::lps_dilatation_peri_order(theta[i], m[i])
                   : pdfrac::lps_dilatation_from_sum(moduli_of(type[i], type[i]), m[i], theta[i]);
  family->forward_array(theta, 1);
  // m is fixed at the build: the ghosts need it again only when they change
  if (neighbor->ago == 0 || m_sent_version != family->partner_version() || m_sent_nall != nall) {
    family->forward_array(m, 1);
    m_sent_version = family->partner_version();
    m_sent_nall = nall;
  }
  for (int i = 0; i < nall; i++) {
    node_v[i] = m[i] > 0.0 ? 1.0 / m[i] : 0.0;
    node_u[i] = theta[i] * node_v[i];
  }
}

void PairPDLPS::tally_dilatation_energy(pdfrac::LpsLoopOutput &lout) const
{
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) {
    const double wi = pdfrac::lps_dilatation_energy(moduli_of(type[i], type[i]), theta[i]);
    if (lout.eflag_global) lout.eng += wi;
    if (lout.eflag_atom) lout.eatom[i] += wi;
  }
}

// compat lps: how much of peri/lps's breaking rule this step needs (its node state is
// set up here, for the loops to read)
pdfrac::LpsPeriTracking PairPDLPS::begin_force_rows()
{
  if (!compat_lps) return pdfrac::LpsPeriTracking::None;
  const pdfrac::LpsPeriTracking tracking = peri_tracking();
  if (tracking == pdfrac::LpsPeriTracking::Full) begin_peri_breaking(peri_state);
  return tracking;
}

void PairPDLPS::end_force_rows(pdfrac::LpsPeriTracking tracking)
{
  if (!compat_lps) return;
  if (tracking == pdfrac::LpsPeriTracking::Full)
    end_peri_breaking();
  else
    uniform_node_s0();
  after_fresh = family->fresh;
}

/* ----------------------------------------------------------------------
   compat lps: peri/lps's node critical stretch. Up to LAMMPS 4 Feb 2025 a bond breaks when
   s > min(s0_i, s0_j), s0 of the previous step; from 4 Jul 2026 on when
   s > s00_ij - alpha_ij max(smin_i, smin_j), smin the smallest stretch of the previous step
   (pdfrac_compat.h picks the rule of the tree). The step right after the build is
   peri/lps's setup, when its bonds do not exist yet: the node state stays as it is, and
   nothing breaks in the next step by the older rule (its s0 are still unset).
   With alpha = 0 and one s00 for all type pairs, either rule is s > s00 from then on, and
   the node state need not be tracked bond by bond.
------------------------------------------------------------------------- */

pdfrac::LpsPeriTracking PairPDLPS::peri_tracking() const
{
  using pdfrac::LpsPeriTracking;
  if (family->fresh) return LpsPeriTracking::None;
  const int n = atom->ntypes;
  bool uniform = true;
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) uniform = uniform && alpha[i][j] == 0.0 && s00[i][j] == s00[1][1];
  if (!uniform) return LpsPeriTracking::Full;
  if (after_fresh && !PDFRAC_PMB_PER_BOND_S0) return LpsPeriTracking::None;
  return LpsPeriTracking::Uniform;
}

// the node s0 the tracking would give with alpha = 0: s00 at every node that has a family
// (peri/lps keeps a node's last s0 when its bonds are gone)
void PairPDLPS::uniform_node_s0()
{
  if (family->fresh) return;
  const double *m = family->family_sum0();
  double *s0 = atom->s0;
  for (int i = 0; i < atom->nlocal; i++)
    if (m[i] > 0.0) s0[i] = s00[1][1];
}

void PairPDLPS::begin_peri_breaking(pdfrac::LpsPeriBreaking &peri)
{
  neg_s0_next.assign(atom->nmax, DBL_MAX);
  smin_next.assign(atom->nmax, DBL_MAX);
  peri.per_bond = PDFRAC_PMB_PER_BOND_S0 != 0;
  peri.s0node = atom->s0;
  peri.smin = pdfrac::compat::pmb_node_min_stretch(atom);
  peri.neg_s0_next = neg_s0_next.data();
  peri.smin_next = smin_next.data();
}

void PairPDLPS::end_peri_breaking()
{
  family->reverse_min_array(neg_s0_next.data());
  family->reverse_min_array(smin_next.data());
  double *s0 = atom->s0;
  double *smin = pdfrac::compat::pmb_node_min_stretch(atom);
  for (int i = 0; i < atom->nlocal; i++) {
    // a node without intact bonds: nothing breaks at it (as its sentinel values say)
    s0[i] = neg_s0_next[i] == DBL_MAX ? DBL_MAX : -neg_s0_next[i];
    if (smin) smin[i] = smin_next[i] == DBL_MAX ? -DBL_MAX : smin_next[i];
  }
}

// broken bonds leave their rows, ascending per row (both loops list them so)
void PairPDLPS::remove_broken_bonds()
{
  std::vector<int> bonds;
  for (size_t k = 0; k < broken_now.size();) {
    const int i = broken_now[k].first;
    bonds.clear();
    for (; k < broken_now.size() && broken_now[k].first == i; k++)
      bonds.push_back(broken_now[k].second);
    family->remove_bonds(i, bonds.data(), (int) bonds.size());
  }
}

/* ----------------------------------------------------------------------
   PDEnergyModel: W_i of every node at the current positions, every stored bond intact
   (nothing is removed)
------------------------------------------------------------------------- */

bool PairPDLPS::node_energy_density(double *w)
{
  if (!family || !family->built() || !family->family_sum0()) return false;
  family->ensure_local();
  grow_node_arrays();
  prepare_geometry();
  // the dilatation of this sum in a scratch array: the step's own stays what the last force
  // computation used (compute pd/dilatation/atom reads it)
  std::vector<double> scratch(nmax_theta, 0.0);
  double *const step_theta = theta;
  theta = scratch.data();
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  std::size_t nstored = 0;
  for (int i = 0; i < nlocal; i++) nstored += family->nbond[i];
  bond_length.resize(nstored);
  for (int i = 0; i < nall; i++) w[i] = 0.0;
  std::vector<std::pair<int, int>> none;
  const RowShare all{0, nlocal, 0};
  dilatation_rows(all, theta, none, false);
  finish_dilatation();
  std::vector<double> fscratch(3 * (size_t) atom->nmax, 0.0);
  pdfrac::LpsLoopOutput lout;
  lout.f = fscratch.data();
  lout.eatom = w;
  lout.eflag_atom = true;
  tally_dilatation_energy(lout);
  // the whole of each bond end's deviatoric energy, Silling's order (nothing breaks here)
  const bool compat = compat_lps;
  compat_lps = false;
  force_rows(all, lout, true, pdfrac::LpsPeriTracking::None, nullptr);
  compat_lps = compat;
  theta = step_theta;
  // (the ghosts' deviatoric shares belong to their owners)
  family->reverse_sum_array(w);
  return true;
}

// sum_i V_i W_i over this rank's nodes
double PairPDLPS::elastic_energy()
{
  std::vector<double> w(atom->nmax, 0.0);
  if (!node_energy_density(w.data())) return 0.0;
  const double *vfrac = atom->vfrac;
  double sum = 0.0;
  for (int i = 0; i < atom->nlocal; i++) sum += w[i] * vfrac[i];
  return sum;
}
