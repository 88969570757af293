/* ----------------------------------------------------------------------
   PDFRAC: bond families (internal fix PD_FAMILY): the build - the scan of the candidate
   pairs, the first pass (row sizes, nearest nodes), the rows, the grid-anisotropy
   correction and stiffness scaling, the family volumes, and the pre-cracks and no-fail
   marks applied at every setup. Its lamina part is in fix_pd_family_lamina.cpp, the checks
   of the node set it calls in fix_pd_family_checks.cpp.
------------------------------------------------------------------------- */

#include "fix_pd_family.h"

#include "core/lamina.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_nofail.h"
#include "fix_pd_precrack.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "core/family_scaling.h"
#include "core/graded_search.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

using namespace LAMMPS_NS;
using pdfrac::PDBondModel;

namespace {
// two nodes closer than this fraction of the node spacing are one node given twice
constexpr double kDuplicateFraction = 1.0e-9;
}    // namespace

/* ---------------------------------------------------------------------- */

void FixPDFamily::build_families(bool from_reference)
{
  auto model = dynamic_cast<PDBondModel *>(force->pair);
  // a model without its own scaling scales nothing
  struct NoScaling : pdfrac::PDBondScaling {};
  static NoScaling no_scaling;
  scaling = dynamic_cast<pdfrac::PDBondScaling *>(force->pair);
  if (!scaling) scaling = &no_scaling;
  const double rmax = model->max_bond_length();

  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  const double prd[3] = {domain->xprd, domain->yprd, domain->zprd};
  const char *axis = "xyz";
  for (int d = 0; d < domain->dimension; d++)
    if (periodic[d] && prd[d] <= 2.0 * rmax)
      error->all(FLERR,
                 "Fix PD_FAMILY: periodic box length {} along {} must exceed twice the "
                 "largest bond length {} (each pair of nodes may be bonded once)",
                 prd[d], axis[d], rmax);

  if (!model->node_horizons()) neighbor->build_one(list);
  std::vector<double> xnow;
  if (from_reference) xnow = move_to_reference_positions();
  find_candidates(model);

  scaling->prepare_bonds();
  fibers = scaling->has_fiber_bonds();
  state_sums = model->keeps_family_sum();
  if (fibers || state_sums) grow_arrays(atom->nmax);
  const std::vector<double> nearest = count_partners(model);
  store_bonds(model);

  // the reference configuration, for pre-cracks and contact (compat pmb: as peri/pmb, the
  // x0 LAMMPS set at creation; a rebuild keeps it)
  double **x = atom->x;
  double **x0 = atom->x0;
  if (!model->keeps_atom_x0() && !from_reference) {
    for (int i = 0; i < atom->nlocal; i++)
      for (int d = 0; d < 3; d++) x0[i][d] = x[i][d];
    forward_array(x0[0], 3);
  }

  find_lamina_bulk(model);
  correct_grid_anisotropy(model);
  fit_lamina_moments(model);
  scale_bond_stiffness(model);
  correct_patch_test(model);
  // (before the table is made: the build's peak memory)
  release_candidates();
  report_lamina(model);
  compress_geometry();
  compute_family_volumes();
  if (from_reference) std::copy(xnow.begin(), xnow.end(), &x[0][0]);
  dt_reference = 0.0;
  version++;
  partners_renumbered();
  record_build_horizons(model);
  precrack_cut = 0;
  check_families_not_empty(model, nearest);
  log_build(model);
}

// the occasional list's pairs, or (graded sets) those of the nodes' own reaches at the
// positions of the build (the reference positions of a rebuild)
void FixPDFamily::find_candidates(PDBondModel *model)
{
  if (model->node_horizons()) {
    find_graded_candidates(model);
    return;
  }
  candidates = {list->inum, list->ilist, list->numneigh, list->firstneigh};
}

void FixPDFamily::find_graded_candidates(PDBondModel *model)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const double *h = model->node_horizons();
  double **x = atom->x;
  std::vector<pdfrac::SearchNode> nodes(nall);
  for (int i = 0; i < nall; i++)
    nodes[i] = {{x[i][0], x[i][1], x[i][2]}, h[i], model->node_spacing(atom->vfrac[i])};
  // the bonds' owners' rows, and the pairs the check of duplicate nodes looks at; the
  // patch-test correction probes every node's whole neighbourhood
  const double zon = domain->dimension == 2 ? 0.0 : 1.0;
  double *vfrac = atom->vfrac;
  pdfrac::SearchKeep keep = [&](int i, int j, double r2) {
    const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], zon * (x[j][2] - x[i][2])};
    const double tiny = kDuplicateFraction * model->node_spacing(vfrac[i]);
    return owns_bond(xi, h, i, j) || r2 <= tiny * tiny;
  };
  pdfrac::CandidateRows rows = pdfrac::graded_candidates(
      domain->dimension, nlocal, nodes,
      [model](double hi, double dxi, double hj, double dxj) {
        return model->graded_reach(hi, dxi, hj, dxj);
      },
      model->corrects_patch_test() ? pdfrac::SearchKeep() : keep);
  graded_ilist.resize(nlocal);
  graded_firstneigh.resize(nlocal);
  for (int i = 0; i < nlocal; i++) {
    graded_ilist[i] = i;
    graded_firstneigh[i] = const_cast<int *>(rows.row(i));
  }
  graded_numneigh.swap(rows.count);
  graded_blocks.swap(rows.blocks);
  graded_block_end.swap(rows.block_end);
  graded_nearest2.swap(rows.nearest2);
  candidates = {nlocal, graded_ilist.data(), graded_numneigh.data(), graded_firstneigh.data()};
}

void FixPDFamily::release_candidates()
{
  std::vector<int>().swap(graded_ilist);
  std::vector<int>().swap(graded_numneigh);
  std::vector<std::vector<int>>().swap(graded_blocks);
  std::vector<int>().swap(graded_block_end);
  std::vector<double>().swap(graded_nearest2);
  std::vector<int *>().swap(graded_firstneigh);
  candidates = {0, nullptr, nullptr, nullptr};
}

// a rebuild takes the bond vectors at the reference positions x0, of which the nodes may
// have moved: the list of the current positions holds every pair within the family cutoff
// there if no node moved more than half the skin. Returns the current positions (local and
// ghost nodes), put back after the build
std::vector<double> FixPDFamily::move_to_reference_positions()
{
  double **x = atom->x;
  double **x0 = atom->x0;
  const int nall = atom->nlocal + atom->nghost;
  std::vector<double> xnow;
  forward_array(x0[0], 3);
  xnow.assign(&x[0][0], &x[0][0] + 3 * (size_t) nall);
  double umax = 0.0, umax_all = 0.0;
  for (int i = 0; i < nall; i++) {
    const double d[3] = {x[i][0] - x0[i][0], x[i][1] - x0[i][1], x[i][2] - x0[i][2]};
    double u[3] = {d[0], d[1], d[2]};
    pdfrac::compat::minimum_image(domain, u[0], u[1], u[2]);
    if (i < atom->nlocal) umax = MAX(umax, sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
    // x0 of this image (a ghost's x0 is its owner's): exactly x0 without a periodic shift
    for (int k = 0; k < 3; k++) x[i][k] = x0[i][k] + (d[k] - u[k]);
  }
  MPI_Allreduce(&umax, &umax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  if (2.0 * umax_all > neighbor->skin) {
    std::copy(xnow.begin(), xnow.end(), &x[0][0]);
    error->all(FLERR,
               "Fix PD_FAMILY: the {}: the families are rebuilt at the reference positions, "
               "but nodes moved up to {:.6g} from them, more than half the neighbor skin "
               "{:.6g}; give this run a larger skin ('neighbor {:.3g} bin')",
               horizon_changes.empty() ? std::string("horizon changed") : horizon_changes[0],
               umax_all, neighbor->skin, 2.5 * umax_all);
  }
  return xnow;
}

// first pass over the candidate pairs: the row sizes (maxbond), and each node's nearest node
// (both ends of each pair) and any two nodes at one position, checked; returns the nearest
// distances of the local nodes
std::vector<double> FixPDFamily::count_partners(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  std::vector<int> count(nlocal, 0);
  std::vector<double> nearest(nlocal, DBL_MAX);
  std::vector<double> tiny2(nlocal);
  for (int i = 0; i < nlocal; i++) {
    const double tiny = kDuplicateFraction * model->node_spacing(atom->vfrac[i]);
    tiny2[i] = tiny * tiny;
  }
  const tagint *tag = atom->tag;
  tagint dup_lo = 0, dup_hi = 0;
  scan_candidate_bonds(
      model, [&](int i, int, double, double, int) { count[i]++; },
      [&](int i, int j, double r2) {
        if (r2 < nearest[i]) nearest[i] = r2;
        if (r2 <= tiny2[i]) {
          const tagint lo = MIN(tag[i], tag[j]), hi = MAX(tag[i], tag[j]);
          if (dup_lo == 0 || lo < dup_lo || (lo == dup_lo && hi < dup_hi)) {
            dup_lo = lo;
            dup_hi = hi;
          }
        }
      });
  // (a graded set's rows may hold one end of each pair only: its search saw both)
  for (size_t i = 0; i < graded_nearest2.size() && i < nearest.size(); i++)
    nearest[i] = MIN(nearest[i], graded_nearest2[i]);
  for (double &r : nearest)
    if (r != DBL_MAX) r = sqrt(r);
  check_nearest_nodes(model, nearest, dup_lo, dup_hi);
  int mymax = 0;
  for (int c : count) mymax = MAX(mymax, c);
  MPI_Allreduce(&mymax, &maxbond, 1, MPI_INT, MPI_MAX, world);
  return nearest;
}

// second pass: the rows, with each bond's partner and geometry
void FixPDFamily::store_bonds(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  // each bond's geometry first as an index into the distinct values found (per bond with
  // storage bond, or once there are too many); compress_geometry() makes the table. The
  // list's partner is the image within the horizon: the rows start with local indices.
  use_table = false;
  table.clear();
  build_indexed = model->geometry_storage() != PDBondModel::STORAGE_BOND;
  build_table.clear();
  build_lookup.clear();
  allocate_rows(nlocal);
  set_exchange_size();

  const double *node_h = model->node_horizons();
  for (int i = 0; i < nlocal; i++) {
    nbond[i] = nbroken[i] = 0;
    nfirst[i] = -1;
  }
  // the last look at a graded set's candidates, unless the patch-test correction probes
  // them: each block goes as soon as its rows are stored, so that the rows take its place
  const bool release = !graded_blocks.empty() && !model->corrects_patch_test();
  size_t next_block = 0;
  auto row_done = [&](int ii) {
    while (release && next_block < graded_blocks.size() && ii + 1 >= graded_block_end[next_block])
      std::vector<int>().swap(graded_blocks[next_block++]);
  };
  auto store = [&](int i, int j, double r, double w, int kind) {
    const int b = nbond[i];
    partner[i][b] = j;
    std::uint32_t index = 0;
    if (build_indexed &&
        !intern_build_geometry(bond_geometry(model, node_h, i, j, r, w, kind), index))
      expand_build_geometry();
    if (build_indexed)
      build_index[i][b] = (std::uint16_t) index;
    else {
      r0_direct[i][b] = r;
      weight_direct[i][b] = w;
    }
    if (nofail_direct) nofail_direct[i][b] = kind == PDBondModel::BOND_FIBER ? DIRECT_FIBER : 0;
    nbond[i] = b + 1;
  };
  scan_candidate_bonds(
      model, store, [](int, int, double) {}, row_done);
  local_mode = true;
  keep_index_tags();
  bigint mine = 0;
  for (int i = 0; i < nlocal; i++) mine += nbond[i];
  MPI_Allreduce(&mine, &nbond_total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
}

void FixPDFamily::log_build(PDBondModel *model)
{
  const double rmax = model->max_bond_length();
  if (comm->me == 0) {
    utils::logmesg(lmp,
                   "PD_FAMILY: {} bonds built (each stored once), up to {} per node "
                   "stored, largest bond {:.6g}\n",
                   nbond_total, maxbond, rmax);
    if (use_table)
      utils::logmesg(lmp,
                     "PD_FAMILY: {} distinct bond geometries, kept in a table: {} bytes per "
                     "bond\n",
                     table.size(), bytes_per_bond());
    else
      utils::logmesg(lmp, "PD_FAMILY: bond geometries stored per bond ({}): {} bytes per bond\n",
                     model->geometry_storage() == PDBondModel::STORAGE_BOND
                         ? std::string("storage bond")
                         : fmt::format("more than {} distinct", kMaxTable),
                     bytes_per_bond());
  }
}

/* ----------------------------------------------------------------------
   every pair of nodes of the full list that makes a bond, seen from its owner: the node
   from which the reference bond vector points into the lower half space, z first (the
   lexicographic sign of (z, y, x) of x_j - x_i is negative). Exactly one node of each pair
   owns the bond, and on a grid each node owns about half of its family, whatever the atom
   IDs. LAMMPS orders atoms with z slowest (create_atoms, atom sorting): the bonds across a
   periodic z boundary then sit on the first rows, which pd/bond/omp's first thread (the
   one writing the ghosts) keeps whole, and partners come before their owner in memory
   (measured 1.5 % faster on a periodic block than the other way round). On graded sets a
   bond between two horizons belongs to the node of the smaller one: a coarse node next to
   finer ones has up to 8 times (3D) more partners than the fine node it borders, so rows,
   padded to the longest, would double.
------------------------------------------------------------------------- */

bool FixPDFamily::owns_bond(const double *xi, const double *node_h, int i, int j)
{
  if (node_h && node_h[i] != node_h[j]) return node_h[i] < node_h[j];
  return xi[2] < 0.0 || (xi[2] == 0.0 && (xi[1] < 0.0 || (xi[1] == 0.0 && xi[0] < 0.0)));
}

template <class Visit, class Each, class RowDone>
void FixPDFamily::scan_candidate_bonds(PDBondModel *model, Visit visit, Each each, RowDone row_done)
{
  double **x = atom->x;
  double *vfrac = atom->vfrac;
  int *type = atom->type;
  double w;
  // 2D nodes lie on z = 0 to round-off (check_2d_plane): xi_z = 0 keeps such z out of the
  // owner rule and the lengths
  const double zon = domain->dimension == 2 ? 0.0 : 1.0;
  const double *node_h = model->node_horizons();
  for (int ii = 0; ii < candidates.inum; ii++) {
    const int i = candidates.ilist[ii];
    const int *jlist = candidates.firstneigh[i];
    for (int jj = 0; jj < candidates.numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], zon * (x[j][2] - x[i][2])};
      each(i, j, xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      if (!owns_bond(xi, node_h, i, j)) continue;
      const double r = sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      const bool bond = node_h ? model->make_graded_bond(type[i], type[j], xi, r, vfrac[i],
                                                         vfrac[j], node_h[i], node_h[j], w)
                               : model->make_bond(type[i], type[j], xi, r, vfrac[i], vfrac[j], w);
      if (bond) visit(i, j, r, w, PDBondModel::BOND_MATRIX);
      // a fiber bond is a second bond between the same nodes (Hu 2012 section 4.4)
      if (fibers && scaling->make_fiber_bond(i, j, xi, r, w))
        visit(i, j, r, w, PDBondModel::BOND_FIBER);
    }
    row_done(ii);
  }
}

/* ----------------------------------------------------------------------
   stiffness scaling (the model decides which kinds and to what): the surface correction
   (energy method, cf. Le & Bobaru 2018) compares a node's stiffness sum
   m_i = sum_j c w |xi| V_j (4 W_i / eps^2 under isotropic strain eps) with the bulk
   continuum value; lamina bonds (Hu 2012 section 4.4) are scaled to their continuum sums
   in the bulk, from the fullest family of their class, or node by node with the surface
   correction. Each bond is scaled by the mean of the factors of its two nodes.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   matrix bonds of the types the model asks for: weight x (1 + beta cos 4 theta), with beta
   of each scaling class from its fullest families (the bulk; on a grid all of them have
   the same sums), so that Q11 = 3 Q12 there (core/lamina.h). Before the stiffness scaling,
   which then restores the family sums.
------------------------------------------------------------------------- */

void FixPDFamily::correct_grid_anisotropy(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  double **x = atom->x;
  int any = 0, any_all = 0;
  for (int i = 0; i < nlocal && !any; i++)
    if (scaling->corrects_grid_anisotropy(type[i])) any = 1;
  MPI_Allreduce(&any, &any_all, 1, MPI_INT, MPI_MAX, world);
  if (!any_all) return;

  const int nclass = scaling->scale_classes();
  const int nmax = atom->nmax;
  std::vector<double> full(nmax), num(nmax), den(nmax);
  auto terms = [&](int i, int j, int b, double &r) {
    const double d[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
    r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    return scaling->anisotropy_terms(type[i], type[j], d, r, r0(i, b), weight(i, b));
  };
  auto matrix_sum = [&](std::vector<double> &sum, int moment) {
    sum_over_bonds(sum.data(), [&](int i, int j, int b) {
      if (this->kind(i, b) != PDBondModel::BOND_MATRIX) return 0.0;
      double r;
      const pdfrac::PDBondScaling::AnisotropyTerms t = terms(i, j, b, r);
      if (moment == 0 || r == 0.0) return moment == 0 ? t.moment_weight : 0.0;
      return moment == 1 ? t.moment_weight * t.g : t.moment_weight * t.g * t.h;
    });
  };
  matrix_sum(full, 0);
  matrix_sum(num, 1);
  matrix_sum(den, 2);

  // per class: the sums of its fullest families
  std::vector<double> fullest(nclass, 0.0), fullest_all(nclass, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const int c = scaling->scale_class(i);
    fullest[c] = MAX(fullest[c], full[i]);
  }
  MPI_Allreduce(fullest.data(), fullest_all.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  std::vector<double> nd(3 * nclass, 0.0), nd_all(3 * nclass, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const int c = scaling->scale_class(i);
    if (!scaling->corrects_grid_anisotropy(type[i]) || full[i] < (1.0 - 1.0e-9) * fullest_all[c])
      continue;
    nd[3 * c] += num[i];
    nd[3 * c + 1] += den[i];
    nd[3 * c + 2] += 1.0;
  }
  MPI_Allreduce(nd.data(), nd_all.data(), 3 * nclass, MPI_DOUBLE, MPI_SUM, world);

  std::vector<double> beta(nmax, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const int c = scaling->scale_class(i);
    if (scaling->corrects_grid_anisotropy(type[i]) && nd_all[3 * c + 2] > 0.0)
      beta[i] = pdfrac::isotropy_beta(nd_all[3 * c], nd_all[3 * c + 1]);
  }
  forward_array(beta.data(), 1);
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      if (this->kind(i, b) != PDBondModel::BOND_MATRIX) continue;
      const int j = (int) partner[i][b];
      double r;
      const pdfrac::PDBondScaling::AnisotropyTerms t = terms(i, j, b, r);
      if (r > 0.0) set_build_weight(i, b, weight(i, b) * (1.0 + 0.5 * (beta[i] + beta[j]) * t.h));
    }
}

void FixPDFamily::scale_bond_stiffness(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  double **x = atom->x;
  const int nclass = scaling->scale_classes();
  for (int kind : {PDBondModel::BOND_MATRIX, PDBondModel::BOND_FIBER}) {
    if (!scaling->scales_bonds(kind)) continue;
    std::vector<double> sum(atom->nmax, 0.0);
    sum_over_bonds(sum.data(), [&](int i, int j, int b) {
      if (this->kind(i, b) != kind) return 0.0;
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
      return model->bond_stiffness(type[i], type[j], kind) * weight(i, b) * r0(i, b) *
             scaling->bond_alignment(i, j, kind, xi);
    });
    std::vector<double> mine(nclass, 0.0), fullest(nclass, 0.0);
    for (int i = 0; i < nlocal; i++) {
      const int c = scaling->scale_class(i);
      mine[c] = MAX(mine[c], sum[i]);
    }
    MPI_Allreduce(mine.data(), fullest.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
    std::vector<double> factor(atom->nmax, 0.0);
    for (int i = 0; i < nlocal; i++)
      factor[i] = scaling->family_scale(i, kind, sum[i], fullest[scaling->scale_class(i)]);
    forward_array(factor.data(), 1);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++)
        if (this->kind(i, b) == kind)
          set_build_weight(i, b,
                           weight(i, b) * pdfrac::bond_factor(factor[i], factor[partner[i][b]]));
  }
}

/* ----------------------------------------------------------------------
   initial family volume of every node: bonds stored on either end contribute
------------------------------------------------------------------------- */

void FixPDFamily::compute_family_volumes()
{
  sum_over_bonds(vfamily0, [&](int i, int, int b) { return weight(i, b); });
  if (state_sums) {
    auto model = dynamic_cast<PDBondModel *>(force->pair);
    const int *type = atom->type;
    double **x0 = atom->x0;
    sum_over_bonds(sum0, [&](int i, int j, int b) {
      double stored = r0(i, b);
      if (x0) {
        const double d[3] = {x0[i][0] - x0[j][0], x0[i][1] - x0[j][1], x0[i][2] - x0[j][2]};
        stored = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      }
      return model->family_sum_term(type[i], type[j], r0(i, b), weight(i, b), stored);
    });
  }
  if (fibers)
    sum_over_bonds(vfiber0, [&](int i, int, int b) {
      return kind(i, b) == PDBondModel::BOND_FIBER ? weight(i, b) : 0.0;
    });
}

/* ----------------------------------------------------------------------
   pre-cracks break bonds that cross them; no-fail groups protect bonds.
   Both are idempotent, so they are applied at every setup.
------------------------------------------------------------------------- */

void FixPDFamily::apply_precracks_and_nofail(bool built_now)
{
  std::vector<FixPDPrecrack *> cracks;
  for (auto f : pdfrac::compat::fixes_by_style(modify, "pd/precrack"))
    cracks.push_back(static_cast<FixPDPrecrack *>(f));
  // a fix applied for the first time counts the bonds of each of its cracks (each crack on
  // its own, so that one behind another is not idle)
  std::vector<std::vector<bigint>> counts(cracks.size());
  for (size_t c = 0; c < cracks.size(); c++)
    if (cracks[c]->needs_report()) counts[c].assign(cracks[c]->ngeometries(), 0);
  int nofail_bits = 0;
  for (auto f : pdfrac::compat::fixes_by_style(modify, "pd/nofail")) nofail_bits |= f->groupbit;

  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  double **x0 = atom->x0;
  bigint cut = 0, unmarked = 0;
  std::vector<int> gone;
  for (int i = 0; i < nlocal; i++) {
    gone.clear();
    for (int b = 0; b < nbond[i]; b++) {
      const int j = (int) partner[i][b];
      const int jmask = mask[j];
      const bool protect = ((mask[i] | jmask) & nofail_bits) != 0;
      if (nofail(i, b) && !protect) unmarked++;
      set_nofail(i, b, protect);
      if (cracks.empty()) continue;
      double xi[3] = {x0[j][0] - x0[i][0], x0[j][1] - x0[i][1], x0[j][2] - x0[i][2]};
      pdfrac::compat::minimum_image(domain, xi[0], xi[1], xi[2]);
      const double q[3] = {x0[i][0] + xi[0], x0[i][1] + xi[1], x0[i][2] + xi[2]};
      bool cut_here = false;
      for (size_t c = 0; c < cracks.size(); c++) {
        if (!counts[c].empty())
          cut_here = cracks[c]->cuts(mask[i], jmask, x0[i], q, counts[c].data()) || cut_here;
        else if (!cut_here)
          cut_here = cracks[c]->cuts(mask[i], jmask, x0[i], q);
      }
      if (cut_here) gone.push_back(b);
    }
    if (!gone.empty()) remove_bonds(i, gone.data(), (int) gone.size());
    cut += gone.size();
  }
  if (cut) partners_renumbered();
  // marks from a restart file, or of a fix pd/nofail since removed: said, as they may break now
  bigint unmarked_all = 0;
  MPI_Allreduce(&unmarked, &unmarked_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (comm->me == 0 && unmarked_all)
    error->warning(FLERR,
                   "Fix PD_FAMILY: {} bonds lose their no-fail mark: no fix pd/nofail covers them "
                   "now (after read_restart, define fix pd/nofail again)",
                   unmarked_all);
  if (!cracks.empty()) {
    bigint cut_all = 0;
    MPI_Allreduce(&cut, &cut_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    precrack_cut += cut_all;
    if (comm->me == 0 && cut_all)
      utils::logmesg(lmp, "PD_FAMILY: {} bonds cut by pre-cracks\n", cut_all);
  }
  const double reach = dynamic_cast<PDBondModel *>(force->pair)->max_bond_length();
  for (size_t c = 0; c < cracks.size(); c++) {
    if (counts[c].empty()) continue;
    std::vector<bigint> all(counts[c].size(), 0);
    MPI_Allreduce(counts[c].data(), all.data(), (int) all.size(), MPI_LMP_BIGINT, MPI_SUM, world);
    cracks[c]->report_idle_geometries(all, reach, built_now);
  }
}
