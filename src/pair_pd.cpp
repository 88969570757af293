/* ----------------------------------------------------------------------
   PDFRAC: the base of the PD pair styles: construction, the horizons and their mixing,
   init_style's checks and fixes, the stable time step, node damage, the ledger's
   broken-bond forces, the loop's output arrays and extract. The keywords are in
   pair_pd_settings.cpp, contact in pair_pd_contact.cpp.
------------------------------------------------------------------------- */

#include "pair_pd.h"

#include "atom.h"
#include "comm.h"
#include "core/family_scaling.h"
#include "core/spectral_bound.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pdfrac_compat.h"
#include "pdfrac_mpi.h"
#include "update.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

using namespace LAMMPS_NS;
using pdfrac::CriticalStretch;

static constexpr const char *kFamilyId = FixPDFamily::family_id();
static constexpr const char *kLedgerId = "PD_LEDGER";

/* ---------------------------------------------------------------------- */

PairPD::PairPD(LAMMPS *lmp, const char *style) :
    Pair(lmp), style(style), model(pdfrac::Model::ThreeD), volume_rule(pdfrac::VolumeRule::HHB),
    thickness(1.0), model_set(false), volume_set(false), thickness_set(false), contact_set(false),
    surface(false), storage(STORAGE_AUTO), unstable_warn(false), families_were_built(false),
    damage_law(&pdfrac::damage_law<CriticalStretch>()), damage_values(), step_law(damage_law),
    graded(false), built_graded(false), horizon_rule(pdfrac::HorizonRule::Mean), patch_graded(true),
    graded_hmin(0.0), graded_hmax(0.0), delta(nullptr), youngs(nullptr), g0(nullptr),
    cut_global(0.0), max_spacing(0.0), family(nullptr), uniform_volume(false), uniform_v(1.0),
    dt_stable(0.0), stiffness(nullptr), nmax_stiffness(0), dt_sharp(0.0), sharp_version(-1),
    node_damage(nullptr), intact_now(nullptr), nmax_damage(0), energy_broken(0.0),
    track_broken(false), broke_now(false), reverse_broken(false), contact(CONTACT_NONE),
    contact_cut(0.0), contact_box_fixed(false), contact_counted_ghosts_count(0.0),
    contact_found_now(false)
{
  single_enable = 0;
  restartinfo = 1;
  manybody_flag = 1;    // bond forces are not pairwise over a neighbour list
  no_virial_fdotr_compute = 1;
  comm_reverse = 3;    // the ledger's broken-bond forces (a leaf may send fewer of its own)
  model = domain->dimension == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
}

PairPD::~PairPD()
{
  if (copymode) return;
  if (pdfrac::compat::fix_by_id(modify, kFamilyId)) modify->delete_fix(kFamilyId);
  destroy_common();
  memory->destroy(stiffness);
  memory->destroy(node_damage);
  memory->destroy(intact_now);
}

// the arrays of every PD pair, per type pair
void PairPD::allocate_common()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  // the diagonal pairs count as set for LAMMPS's Pair::init, so that init_style can name a
  // missing one (delta = 0 marks it)
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = i == j ? 1 : 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(delta, n + 1, n + 1, "pair:delta");
  memory->create(youngs, n + 1, n + 1, "pair:youngs");
  memory->create(g0, n + 1, n + 1, "pair:g0");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) delta[i][j] = 0.0;
}

void PairPD::destroy_common()
{
  if (!allocated) return;
  memory->destroy(setflag);
  memory->destroy(cutsq);
  memory->destroy(delta);
  memory->destroy(youngs);
  memory->destroy(g0);
}

// a type pair without its own pair_coeff: both types need one; the horizon is the mean
void PairPD::mix_horizon(int i, int j)
{
  if (!setflag[i][i] || !setflag[j][j])
    error->all(FLERR,
               "Pair style {}: pair_coeff {} {} is not set, and cannot be mixed without "
               "pair_coeff {} {} and {} {}",
               style, i, j, i, i, j, j);
  delta[i][j] = 0.5 * (delta[i][i] + delta[j][j]);
}

/* ----------------------------------------------------------------------
   pd/graded's per-node horizons (d_pd_delta, > 0 on its nodes; other nodes have their
   type's): a set whose nodes all have their type's horizon is not graded (the bonds are
   those of the pair's horizons, bit for bit)
------------------------------------------------------------------------- */

void PairPD::find_graded_horizons()
{
  int flag = -1, cols = -1;
  const int index = atom->find_custom("pd_delta", flag, cols);
  const double *h = (index >= 0 && flag == 1 && cols == 0) ? atom->dvector[index] : nullptr;
  double mine[3] = {-DBL_MAX, -DBL_MAX, 0.0};    // -min, max, any differs from its type's
  for (int i = 0; h && i < atom->nlocal; i++) {
    const double hi = h[i] > 0.0 ? h[i] : delta[atom->type[i]][atom->type[i]];
    const double ht = delta[atom->type[i]][atom->type[i]];
    mine[0] = MAX(mine[0], -hi);
    mine[1] = MAX(mine[1], hi);
    if (fabs(hi - ht) > 1.0e-12 * ht) mine[2] = 1.0;
  }
  double all[3];
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_MAX, world);
  graded = all[2] > 0.0;
  graded_hmin = graded ? -all[0] : 0.0;
  graded_hmax = graded ? all[1] : 0.0;
  if (!graded) return;
  const std::string why = graded_unsupported();
  if (!why.empty())
    error->all(FLERR,
               "Pair style {}: the node set has per-node horizons of pd/graded (from {:.6g} to "
               "{:.6g}, d_pd_delta) that differ from the pair_coeff horizons, but {}",
               style, graded_hmin, graded_hmax, why);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "{}: per-node horizons of pd/graded from {:.6g} to {:.6g}: bonds by the {} "
                   "rule{}; micromodulus and critical stretch of each bond from its horizon\n",
                   style, graded_hmin, graded_hmax, pdfrac::horizon_rule_name(horizon_rule),
                   patch_graded ? " with the patch-test correction" : "");
}

// each node's horizon (local and ghost), or nullptr when the set is not graded
const double *PairPD::node_horizons() const
{
  if (!graded) return nullptr;
  int flag = -1, cols = -1;
  const int index = atom->find_custom("pd_delta", flag, cols);
  const double *h = index >= 0 ? atom->dvector[index] : nullptr;
  const int nall = atom->nlocal + atom->nghost;
  node_h.resize(MAX(nall, 1));
  for (int i = 0; i < nall; i++) {
    const int t = atom->type[i];
    node_h[i] = (h && h[i] > 0.0) ? h[i] : delta[t][t];
  }
  return node_h.data();
}

// the longest bond of the rule (dual: that of the larger horizon), or with the patch-test
// correction the cells of the nodes it probes for free surfaces, 1.05 horizons away
double PairPD::graded_reach(double hi, double dxi, double hj, double dxj) const
{
  const double h = horizon_rule == pdfrac::HorizonRule::Dual
                       ? MAX(hi, hj)
                       : pdfrac::breaking_horizon(horizon_rule, hi, hj);
  const double bond = pdfrac::family_cutoff(volume_rule, h, 0.5 * (dxi + dxj));
  const double probe = patch_graded ? 1.05 * hi + dxj : 0.0;
  return (1.0 + 1.0e-9) * MAX(bond, probe);
}

// the ghosts must also hold every contact partner (contact distance + skin)
double PairPD::pair_cutoff(int i, int j)
{
  // a graded set's longest bond: that of its largest horizon (no rule makes a longer one);
  // the ghosts also hold the cells the patch-test correction probes (graded_reach)
  const double h = graded ? MAX(delta[i][j], graded_hmax) : delta[i][j];
  const double cut = MAX(pdfrac::family_cutoff(volume_rule, h, max_spacing), contact_cut);
  if (i == 1 && j == 1) cut_global = 0.0;
  cut_global = MAX(cut_global, cut);
  if (graded && patch_graded) return MAX(cut, (1.0 + 1.0e-9) * (1.05 * h + max_spacing));
  return cut;
}

/* ----------------------------------------------------------------------
   the default model follows the dimension, which may be set after pair_style
------------------------------------------------------------------------- */

void PairPD::check_model_fits_dimension()
{
  const int dim = domain->dimension;
  if (!model_set) model = dim == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
  if (pdfrac::model_dimension(model) != dim)
    error->all(FLERR, "Pair style {}: model {} does not fit a {}D simulation (dimension {})", style,
               pdfrac::model_name(model), dim, dim);
  if (thickness_set && dim == 3)
    error->all(FLERR, "Pair style {}: thickness is for 2D models only", style);
}

double PairPD::node_spacing(double volume) const
{
  if (domain->dimension == 2) return sqrt(volume / thickness);
  return cbrt(volume);
}

/* ---------------------------------------------------------------------- */

void PairPD::init_style()
{
  if (!atom->peri_flag) error->all(FLERR, "Pair style {} requires atom_style peri", style);
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Pair style {} requires an atom map, see atom_modify map", style);
  if (force->pair != this)
    error->all(FLERR,
               "Pair style {} cannot be a sub-style of pair_style hybrid or "
               "hybrid/overlay",
               style);
  if (!force->newton_pair)
    error->all(FLERR, "Pair style {} requires newton pair on (bonds are stored once)", style);
  if (offset_flag)
    error->all(FLERR,
               "Pair style {}: pair_modify shift yes has no meaning for bonds (their "
               "energy is zero at the reference length); use pair_modify shift no",
               style);
  // (the diagonal setflag is always 1, see allocate_common)
  for (int i = 1; i <= atom->ntypes; i++)
    if (!(delta[i][i] > 0.0))
      error->all(FLERR,
                 "Pair coeff {}: no pair_coeff for types {} {}: every atom type needs "
                 "'pair_coeff {} {} ...' (pairs of two types are mixed from them)",
                 style, i, i, i, i);
  check_model_fits_dimension();
  init_model();
  check_node_volumes();
  find_graded_horizons();
  // contact finds its candidates itself (core/contact_search.h): no LAMMPS neighbour list,
  // whose cutoff would be the contact distance plus the whole skin
  contact_cut = contact != CONTACT_NONE ? 1.35 * max_spacing : 0.0;
  init_fixes();
  // families built on a graded set hold the bonds of its horizons, whose critical stretches
  // the loop takes from the nodes' horizons: both must still be there, or both absent
  if (family->built() && built_graded != graded)
    error->all(FLERR,
               built_graded
                   ? "Pair style {}: the bond families were built on a graded node set, but the "
                     "per-node horizons of pd/graded are gone; after read_restart define 'fix "
                     "PD_GRADED all property/atom d_pd_dx d_pd_delta i_pd_level ghost yes' "
                     "again"
                   : "Pair style {}: the bond families were built with the pair_coeff "
                     "horizons, but the nodes now have per-node horizons of pd/graded that "
                     "differ from them; use 'pair_style none' first to build new families",
               style);
  if (!family->built()) built_graded = graded;
}

// node spacing for partial volumes comes from node volumes, no lattice needed
void PairPD::check_node_volumes()
{
  double vmax = 0.0;
  tagint bad = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->vfrac[i] > 0.0) && (bad == 0 || atom->tag[i] < bad)) bad = atom->tag[i];
    vmax = MAX(vmax, atom->vfrac[i]);
  }
  double vmax_all = 0.0;
  MPI_Allreduce(&vmax, &vmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  tagint bad_all = 0;
  tagint bad_key = bad ? bad : MAXTAGINT;
  MPI_Allreduce(&bad_key, &bad_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (bad_all != MAXTAGINT)
    error->all(FLERR,
               "Pair style {}: node volumes must be > 0, atom {} has none (set group "
               "... volume)",
               style, bad_all);
  max_spacing = node_spacing(vmax_all);
}

// the bond families' fix (created here when the box did not exist at pair_style) and the
// energy ledger's
void PairPD::init_fixes()
{
  Fix *holder = pdfrac::compat::fix_by_id(modify, kFamilyId);
  if (holder && !dynamic_cast<FixPDFamily *>(holder))
    error->all(FLERR,
               "Pair style {}: fix {} (style {}) is not the internal fix of the bond "
               "families; the ID {} is reserved for {}, give your fix another ID",
               style, kFamilyId, holder->style, kFamilyId, style);
  // the broken bonds went with the fix: new families would heal the damage
  if (!holder && families_were_built)
    error->all(FLERR,
               "Pair style {}: fix {} was removed (unfix) after its bond families were "
               "built, with their broken bonds; give the pair_style command again to build new "
               "families from the current positions, or read a restart",
               style, kFamilyId);
  if (!holder) modify->add_fix(fmt::format("{} all PD_FAMILY", kFamilyId));
  family = FixPDFamily::find(modify);
  if (!family) error->all(FLERR, "Pair style {}: internal fix {} is missing", style, kFamilyId);
  // a fix command with its ID replaces the fix (LAMMPS deletes the old one first)
  if (families_were_built && !family->built())
    error->all(FLERR,
               "Pair style {}: fix {} was replaced by a new fix command after its bond "
               "families were built, with their broken bonds; the ID {} is reserved for "
               "{} (give the pair_style command again to build new families)",
               style, kFamilyId, kFamilyId, style);
  // the energy ledger: idle unless a compute pd/energy/ledger asks or the time step exceeds
  // the stable bound (then it stops a run that goes unstable)
  if (!pdfrac::compat::fix_by_id(modify, kLedgerId))
    modify->add_fix(fmt::format("{} all PD_LEDGER", kLedgerId));
}

/* ----------------------------------------------------------------------
   setup: equal node volumes, the stable time step and the timestep against it
------------------------------------------------------------------------- */

void PairPD::find_uniform_volume()
{
  double vrange[2] = {DBL_MAX, DBL_MAX};    // min V, -max V
  for (int i = 0; i < atom->nlocal; i++) {
    vrange[0] = MIN(vrange[0], atom->vfrac[i]);
    vrange[1] = MIN(vrange[1], -atom->vfrac[i]);
  }
  double vall[2];
  MPI_Allreduce(vrange, vall, 2, MPI_DOUBLE, MPI_MIN, world);
  uniform_volume = vall[0] == -vall[1];
  uniform_v = uniform_volume ? vall[0] : 1.0;
}

void PairPD::setup_stable_step()
{
  if (family->built()) families_were_built = true;
  // a pair_coeff, set density or set volume between runs changes the bound: the one of the
  // families as built is kept only while its inputs are the same
  const std::vector<double> inputs = stable_bound_inputs();
  if (!bound_inputs.empty() && inputs != bound_inputs && family->dt_reference > 0.0) {
    family->dt_reference = 0.0;
    if (comm->me == 0)
      utils::logmesg(lmp,
                     "{}: pair coefficients, node densities or volumes changed: stable "
                     "time step computed again from the intact bonds\n",
                     style);
  }
  bound_inputs = inputs;
  dt_stable = stable_timestep(false);
  family->dt_stable = dt_stable;
}

void PairPD::check_timestep()
{
  if (update->whichflag == 1 && update->nsteps > 0 && !(update->dt > 0.0))
    error->all(FLERR,
               "Pair style {}: timestep must be > 0 for a run, got {} (stable bound {:.6g}: "
               "timestep $(0.8*f_PD_FAMILY[3]))",
               style, update->dt, dt_stable);
  if (comm->me != 0 || update->whichflag != 1 || dt_stable <= 0.0) return;
  const double ratio = update->dt / dt_stable;
  utils::logmesg(lmp,
                 "{}: stable time step (Silling-Askari) {:.6g}, timestep {:.6g} = {:.3g} "
                 "of it\n",
                 style, dt_stable, update->dt, ratio);
  // the sharp bound, if it was asked for on these families (it is not computed here)
  const bool sharp = sharp_bound_current(bound_inputs);
  if (sharp)
    utils::logmesg(lmp,
                   "{}: sharp stable time step (f_PD_FAMILY[4]) {:.6g}, timestep {:.3g} of it\n",
                   style, dt_sharp, update->dt / dt_sharp);
  // (a run 0 that only measures the bound takes no step)
  if (update->nsteps > 0 && sharp && update->dt > dt_sharp)
    error->warning(FLERR,
                   "Pair style {}: timestep {:.6g} exceeds the sharp stable bound {:.6g} "
                   "(f_PD_FAMILY[4]) by a factor {:.3g}; the run will become unstable",
                   style, update->dt, dt_sharp, update->dt / dt_sharp);
  else if (ratio > 1.0 && update->nsteps > 0 && !sharp)
    error->warning(FLERR,
                   "Pair style {}: timestep {:.6g} exceeds the stable bound {:.6g} by a "
                   "factor {:.3g}; the run may become unstable (f_PD_FAMILY[4] is the sharp "
                   "bound)",
                   style, update->dt, dt_stable, ratio);
}

// every input of the stable bound but the bonds: the leaf's coefficients, densities, volumes
std::vector<double> PairPD::stable_bound_inputs()
{
  std::vector<double> in;
  add_stable_bound_inputs(in);
  // per node (ID, density, volume)
  pdfrac::NodeChecksum sum;
  for (int i = 0; i < atom->nlocal; i++)
    sum.add_node((std::uint64_t) atom->tag[i], {atom->rmass[i], atom->vfrac[i]});
  const std::uint64_t all = sum.all(world);
  in.push_back((double) (all >> 32));
  in.push_back((double) (all & 0xffffffffULL));
  in.push_back(force->ftm2v);
  return in;
}

double PairPD::stable_timestep(bool intact_only)
{
  if (!family || !family->built()) return 0.0;
  // broken bonds leave the families: the bound of the families as built is kept
  if (!intact_only && family->dt_reference > 0.0) return family->dt_reference;
  if (atom->nmax > nmax_stiffness) {
    memory->destroy(stiffness);
    nmax_stiffness = atom->nmax;
    memory->create(stiffness, nmax_stiffness, "pair:stiffness");
  }
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  family->sum_over_bonds(stiffness, [&](int i, int j, int b) {
    return bond_stiffness(type[i], type[j], family->kind(i, b)) * family->weight(i, b) /
           family->r0(i, b);
  });
  double dtmin = DBL_MAX;
  // a = ftm2v f / rho in the unit style
  const double ftm2v = force->ftm2v;
  for (int i = 0; i < nlocal; i++)
    if (stiffness[i] > 0.0) dtmin = MIN(dtmin, sqrt(2.0 * atom->rmass[i] / (ftm2v * stiffness[i])));
  double all;
  MPI_Allreduce(&dtmin, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  all = all == DBL_MAX ? 0.0 : all;
  if (!intact_only) {
    family->dt_reference = all;
    if (graded) log_stable_step_by_level();
  }
  return all;
}

/* ----------------------------------------------------------------------
   the sharp stable time step: Lanczos iterations (core/spectral_bound.h) on the bond forces
   linearised about the current positions, M u'' = -K u with node masses rho_i V_i and, per
   intact bond, K_ij = c w / xi e e^T V_i V_j (e: unit vector along the bond). Contact forces
   are not in it, as they are not in the Silling-Askari bound. Computed once per build
   (and again after pair_coeff, set density or set volume changed the inputs)
------------------------------------------------------------------------- */

double PairPD::sharp_timestep()
{
  if (!family || !family->built()) return 0.0;
  if (!bond_based())
    error->all(FLERR,
               "Fix PD_FAMILY: f_PD_FAMILY[4], the sharp stable time step, is computed for "
               "the bond-based pair style pd/bond, not for {}: use f_PD_FAMILY[3] (the "
               "Silling-Askari bound)",
               style);
  const std::vector<double> inputs = stable_bound_inputs();
  if (sharp_bound_current(inputs)) return dt_sharp;
  dt_sharp = lanczos_timestep();
  sharp_version = family->geometry_version();
  sharp_inputs = inputs;
  return dt_sharp;
}

// the sharp bound was computed on these families with these inputs
bool PairPD::sharp_bound_current(const std::vector<double> &inputs) const
{
  return dt_sharp > 0.0 && sharp_version == family->geometry_version() && inputs == sharp_inputs;
}

double PairPD::lanczos_timestep()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int dim = domain->dimension;
  const int ntypes = atom->ntypes;
  // c of each type pair and bond kind, read once (not a virtual call per bond and iteration)
  std::vector<double> c(2 * (size_t) (ntypes + 1) * (ntypes + 1), 0.0);
  for (int it = 1; it <= ntypes; it++)
    for (int jt = 1; jt <= ntypes; jt++)
      for (int kind = 0; kind < 2; kind++)
        c[(it * (ntypes + 1) + jt) * 2 + kind] = bond_stiffness(it, jt, kind);
  // y = D^1/2 u with D = rho V / ftm2v: the operator D^-1/2 K D^-1/2 is symmetric
  std::vector<double> scale(nlocal);
  for (int i = 0; i < nlocal; i++) {
    const double m = atom->rmass[i] * atom->vfrac[i];
    scale[i] = m > 0.0 ? sqrt(force->ftm2v / m) : 0.0;
  }
  const int *type = atom->type;
  const double *vfrac = atom->vfrac;
  std::vector<double> u(3 * (size_t) MAX(nall, 1)), g(3 * (size_t) MAX(nall, 1));
  pdfrac::SpectralOperator op;
  op.sum_all = [this](double v) {
    double all = 0.0;
    MPI_Allreduce(&v, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  };
  op.apply = [&](const double *y, double *ay) {
    std::fill(u.begin(), u.end(), 0.0);
    std::fill(g.begin(), g.end(), 0.0);
    for (int i = 0; i < nlocal; i++)
      for (int d = 0; d < dim; d++) u[3 * i + d] = y[dim * i + d] * scale[i];
    family->forward_array(u.data(), 3);
    double **x = atom->x;
    family->for_each_bond([&](int i, int j, int b) {
      const double e[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1],
                           dim == 3 ? x[j][2] - x[i][2] : 0.0};
      const double r2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
      if (!(r2 > 0.0)) return;
      const double k = c[(type[i] * (ntypes + 1) + type[j]) * 2 + family->kind(i, b)] *
                       family->weight(i, b) / family->r0(i, b) * vfrac[i] * vfrac[j] / r2;
      const double t = k * (e[0] * (u[3 * i] - u[3 * j]) + e[1] * (u[3 * i + 1] - u[3 * j + 1]) +
                            e[2] * (u[3 * i + 2] - u[3 * j + 2]));
      for (int d = 0; d < 3; d++) {
        g[3 * i + d] += t * e[d];
        g[3 * j + d] -= t * e[d];
      }
    });
    family->reverse_sum_array(g.data(), 3);
    for (int i = 0; i < nlocal; i++)
      for (int d = 0; d < dim; d++) ay[dim * i + d] = g[3 * i + d] * scale[i];
  };
  std::vector<double> start(dim * (size_t) nlocal);
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < dim; d++)
      start[dim * i + d] = pdfrac::start_entry((std::uint64_t) atom->tag[i], d);
  const double t0 = MPI_Wtime();
  const pdfrac::LanczosResult res = pdfrac::largest_eigenvalue(op, start);
  const double seconds = MPI_Wtime() - t0;
  const double dt = pdfrac::critical_timestep(res.lambda_max);
  const double silling = stable_timestep(false);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "{}: sharp stable time step {:.6g} = {:.4g} times the Silling-Askari bound "
                   "(Lanczos, {} iterations in {:.3g} s, omega_max^2 {:.6g}, last change "
                   "{:.2g}{})\n",
                   style, dt, silling > 0.0 ? dt / silling : 0.0, res.iterations, seconds,
                   res.lambda_max, res.last_change, res.converged ? "" : ", not converged");
  if (!res.converged)
    error->warning(FLERR,
                   "Pair style {}: the sharp stable time step did not converge in {} Lanczos "
                   "iterations (last change {:.2g}): it may be too large",
                   style, res.iterations, res.last_change);
  return dt;
}

// graded sets: each level's own bound (from this build's stiffness sums), which the run's
// time step, the finest's, undercuts on the coarser levels
void PairPD::log_stable_step_by_level()
{
  int flag = -1, cols = -1;
  const int index = atom->find_custom("pd_level", flag, cols);
  if (index < 0 || flag != 0 || cols != 0) return;
  const int *level = atom->ivector[index];
  const int nlevels = 16;
  std::vector<double> dt(nlevels, DBL_MAX), dt_all(nlevels), h(nlevels, 0.0), h_all(nlevels);
  const double *node_h_now = node_horizons();
  for (int i = 0; i < atom->nlocal; i++) {
    const int l = level[i];
    if (l < 0 || l >= nlevels || !(stiffness[i] > 0.0)) continue;
    dt[l] = MIN(dt[l], sqrt(2.0 * atom->rmass[i] / (force->ftm2v * stiffness[i])));
    h[l] = MAX(h[l], node_h_now[i]);
  }
  MPI_Allreduce(dt.data(), dt_all.data(), nlevels, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(h.data(), h_all.data(), nlevels, MPI_DOUBLE, MPI_MAX, world);
  std::string line;
  for (int l = 0; l < nlevels; l++)
    if (dt_all[l] < DBL_MAX)
      line += fmt::format("{}level {} (horizon {:.4g}) {:.4g}", line.empty() ? "" : ", ", l,
                          h_all[l], dt_all[l]);
  if (comm->me == 0 && !line.empty())
    utils::logmesg(lmp, "{}: stable time step by level of pd/graded: {}\n", style, line);
}

/* ----------------------------------------------------------------------
   the surface correction at the build (core/family_scaling.h): one class per type
------------------------------------------------------------------------- */

int PairPD::scale_classes() const
{
  return atom->ntypes;
}

int PairPD::scale_class(int i) const
{
  return atom->type[i] - 1;
}

double PairPD::family_scale(int i, int kind, double sum, double)
{
  if (!surface || kind == BOND_FIBER) return 1.0;
  return pdfrac::surface_factor(bulk_stiffness(atom->type[i]), sum);
}

/* ----------------------------------------------------------------------
   the loop's output arrays
------------------------------------------------------------------------- */

PairPD::LoopOutput PairPD::serial_output()
{
  LoopOutput out;
  out.f = atom->f;
  out.eatom = eatom;
  out.vatom = vatom;
  out.s0next = nullptr;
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

void PairPD::grow_partner_rows(int nslots)
{
  if ((int) partner_store.size() < nslots) partner_store.resize(nslots);
  const size_t need = 4 * (size_t) (atom->nlocal + atom->nghost) + 4;
  for (int k = 0; k < nslots; k++)
    if (partner_store[k].size() < need) partner_store[k].resize(need);
}

double *PairPD::partner_rows(int slot)
{
  // a row never straddles two cache lines
  const auto at = reinterpret_cast<std::uintptr_t>(partner_store[slot].data());
  return reinterpret_cast<double *>((at + 31) & ~(std::uintptr_t) 31);
}

bool PairPD::check_step(const LoopOutput &total)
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
               "Pair style {}: non-finite force on atom {} at step {}: the run is "
               "unstable (timestep {:.6g}, stable bound {:.6g})",
               style, bad_any, update->ntimestep, update->dt, dt_stable);
  return any[1] > 0;
}

/* ----------------------------------------------------------------------
   damage of every node after this step's breaking, for the next step's thresholds
------------------------------------------------------------------------- */

void PairPD::grow_damage_arrays()
{
  if (atom->nmax <= nmax_damage) return;
  // grown, not re-created: the damage of the previous step must survive
  memory->grow(node_damage, atom->nmax, "pair:node_damage");
  memory->grow(intact_now, atom->nmax, "pair:intact_now");
  for (int i = nmax_damage; i < atom->nmax; i++) node_damage[i] = 0.0;
  nmax_damage = atom->nmax;
}

void PairPD::recount_node_damage()
{
  family->sum_over_bonds(intact_now, [&](int i, int, int b) { return family->weight(i, b); });
  finish_node_damage();
}

// this step's intact family volumes, summed in the bond loop, to damage on every node
void PairPD::update_node_damage()
{
  family->reverse_sum_array(intact_now);
  finish_node_damage();
}

void PairPD::finish_node_damage()
{
  const double *v0 = family->vfamily0;
  for (int i = 0; i < atom->nlocal; i++)
    node_damage[i] = v0[i] > 0.0 ? 1.0 - intact_now[i] / v0[i] : 0.0;
  family->forward_array(node_damage, 1);
}

/* ----------------------------------------------------------------------
   reverse communication: the ledger's broken-bond forces, or the leaf's own
------------------------------------------------------------------------- */

int PairPD::pack_reverse_comm(int n, int first, double *buf)
{
  if (!reverse_broken) return pack_reverse_own(n, first, buf);
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < 3; k++) buf[m++] = broken_f[3 * (size_t) i + k];
  return m;
}

void PairPD::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (!reverse_broken) {
    unpack_reverse_own(n, list, buf);
    return;
  }
  for (int k = 0; k < n; k++)
    for (int c = 0; c < 3; c++) broken_f[3 * (size_t) list[k] + c] += buf[3 * k + c];
}

// the force densities of the bonds that broke in this step, summed onto their owned nodes
// (any_broke: on some rank, the same on all)
void PairPD::gather_broken_forces(bool any_broke)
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

/* ---------------------------------------------------------------------- */

void *PairPD::extract(const char *str, int &dim)
{
  // the ghosts whose contact slack is counted every step (tests)
  if (strcmp(str, "contact_counted_ghosts") == 0) {
    contact_counted_ghosts_count =
        contact_box_fixed ? (double) contact_counted_ghosts.size() : (double) atom->nghost;
    dim = 0;
    return (void *) &contact_counted_ghosts_count;
  }
  dim = 2;
  if (strcmp(str, "delta") == 0) return (void *) delta;
  dim = 0;
  if (strcmp(str, "thickness") == 0) return (void *) &thickness;
  if (strcmp(str, "dt_stable") == 0) return (void *) &dt_stable;
  return nullptr;
}

double PairPD::memory_usage()
{
  double bytes = (double) (nmax_stiffness + 2 * nmax_damage) * sizeof(double);
  bytes += (double) contact_pairs.capacity() * sizeof(ContactPair);
  bytes += (double) (contact_xref.capacity() + contact_slack_of.capacity()) * sizeof(double);
  bytes += (double) contact_ref_step.capacity() * sizeof(bigint);
  bytes += (double) contact_candidates.capacity() * sizeof(pdfrac::CandidatePair);
  bytes += (double) (contact_moved.capacity() * sizeof(int) + contact_is_moved.capacity());
  bytes += (double) contact_counted_ghosts.capacity() * sizeof(int);
  bytes += contact_search.bytes();
  for (const auto &rows : partner_store) bytes += (double) rows.capacity() * sizeof(double);
  return bytes;
}
