/* ----------------------------------------------------------------------
   PDFRAC: bond families (internal fix PD_FAMILY)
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
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"
#include "pdfrac_mpi.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

using namespace LAMMPS_NS;
using namespace FixConst;
using PDFRAC_NS::PDBondModel;

namespace {
bool geometry_less(const FixPDFamily::Geometry &a, const FixPDFamily::Geometry &b)
{
  if (a.itype != b.itype) return a.itype < b.itype;
  if (a.jtype != b.jtype) return a.jtype < b.jtype;
  if (a.r0 != b.r0) return a.r0 < b.r0;
  if (a.weight != b.weight) return a.weight < b.weight;
  return a.kind < b.kind;
}

bool geometry_equal(const FixPDFamily::Geometry &a, const FixPDFamily::Geometry &b)
{
  return a.itype == b.itype && a.jtype == b.jtype && a.r0 == b.r0 && a.weight == b.weight &&
         a.kind == b.kind;
}

// distinct values the build keeps before it stores them per bond: the table's limit, with
// room for the values that scaling replaces
constexpr std::size_t kMaxBuildTable = 1 << 18;
// bonds broken between two renumberings that node_damage subtracts one by one (24 MB)
constexpr std::size_t kMaxBrokenLog = 1 << 20;
}    // namespace

std::size_t FixPDFamily::GeometryHash::operator()(const Geometry &g) const
{
  const std::size_t h = std::hash<double>()(g.r0) * 0x9e3779b97f4a7c15ULL;
  return h ^ (std::hash<double>()(g.weight) + (std::size_t) g.itype * 0x100000001b3ULL +
              (std::size_t) g.jtype * 0x1000193ULL + (std::size_t) g.kind);
}

bool FixPDFamily::GeometryEqual::operator()(const Geometry &a, const Geometry &b) const
{
  return geometry_equal(a, b);
}

/* ---------------------------------------------------------------------- */

FixPDFamily::FixPDFamily(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), maxbond(0), nbond(nullptr), nbroken(nullptr), partner(nullptr),
    vfamily0(nullptr), vfiber0(nullptr), fresh(false), dt_stable(0.0), dt_reference(0.0),
    damage_sums_since_last(0), built_flag(0), grown(0), grown_fiber(0), nrows(0), local_mode(false),
    list(nullptr), nbond_total(0), use_table(false), gindex(nullptr), r0_direct(nullptr),
    weight_direct(nullptr), nofail_direct(nullptr), build_indexed(false), build_index(nullptr),
    version(0), partner_version_(0), fibers(false), log_generation(0), comm_array(nullptr),
    comm_width(1)
{
  if (narg != 3) error->all(FLERR, "Illegal fix PD_FAMILY command: takes no arguments");

  restart_global = 1;
  restart_peratom = 1;
  vector_flag = 1;
  size_vector = 3;
  extvector = 0;
  comm_forward = 3;    // at most: x0
  comm_reverse = 1;
  maxexchange_dynamic = 1;
  set_exchange_size();

  create_attribute = 1;    // atoms created later start with an empty family
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixPDFamily::~FixPDFamily()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(nbond);
  memory->destroy(nbroken);
  memory->destroy(vfamily0);
  memory->destroy(vfiber0);
  free_rows();
}

/* ----------------------------------------------------------------------
   rows exist for local atoms only: LAMMPS grows per-atom arrays for ghosts too, and the
   rows are most of the memory
------------------------------------------------------------------------- */

void FixPDFamily::free_rows()
{
  memory->destroy(partner);
  memory->destroy(gindex);
  memory->destroy(r0_direct);
  memory->destroy(weight_direct);
  memory->destroy(nofail_direct);
  memory->destroy(build_index);
  partner = nullptr;
  gindex = nullptr;
  build_index = nullptr;
  r0_direct = weight_direct = nullptr;
  nofail_direct = nullptr;
  nrows = 0;
}

void FixPDFamily::allocate_rows(int n)
{
  free_rows();
  ensure_rows(n);
}

void FixPDFamily::ensure_rows(int n)
{
  if (n <= nrows && partner) return;
  // a little room for atoms arriving by migration (and the slot sorting uses), so that
  // not every arrival reallocates; rows are most of the memory, so the room is small
  nrows = MAX(n, nrows + nrows / 64 + 16);
  const int width = MAX(maxbond, 1);
  memory->grow(partner, nrows, width, "pd_family:partner");
  if (use_table)
    memory->grow(gindex, nrows, width, "pd_family:geometry_index");
  else {
    if (build_indexed)
      memory->grow(build_index, nrows, width, "pd_family:build_index");
    else {
      memory->grow(r0_direct, nrows, width, "pd_family:r0");
      memory->grow(weight_direct, nrows, width, "pd_family:weight");
    }
    memory->grow(nofail_direct, nrows, width, "pd_family:nofail");
  }
}

void FixPDFamily::copy_bond(int i, int from, int to)
{
  partner[i][to] = partner[i][from];
  if (use_table)
    gindex[i][to] = gindex[i][from];
  else {
    r0_direct[i][to] = r0_direct[i][from];
    weight_direct[i][to] = weight_direct[i][from];
    nofail_direct[i][to] = nofail_direct[i][from];
  }
}

void FixPDFamily::remove_bonds(int i, const int *b, int n)
{
  // one part only: each replaced by the row's last bond
  int split = 0;
  remove_bonds(i, b, n, &split);
}

void FixPDFamily::remove_bonds(int i, const int *b, int n, int *split)
{
  // logged for node_damage while the partners are local indices (else the next sum is full);
  // the threads of pd/bond/omp remove the bonds of their own rows at once
  if (local_mode) {
#if defined(_OPENMP)
#pragma omp critical(pdfrac_broken_log)
#endif
    {
      // a long run without reneighbouring: a full sum costs less than a log this long
      if (broken_log.size() > kMaxBrokenLog) {
        broken_log.clear();
        log_generation++;
      }
      for (int k = 0; k < n; k++)
        broken_log.push_back({i, (int) partner[i][b[k]], kind(i, b[k]), weight(i, b[k])});
    }
  }
  // from the back: a bond of the second part is replaced by the row's last bond, one of the
  // first part by the first part's last, whose place the row's last bond takes
  for (int k = n - 1; k >= 0; k--) {
    const int last = nbond[i] - 1;
    if (b[k] >= *split)
      copy_bond(i, last, b[k]);
    else {
      const int first_last = *split - 1;
      copy_bond(i, first_last, b[k]);
      copy_bond(i, last, first_last);
      (*split)--;
    }
    nbond[i]--;
    nbroken[i]++;
  }
}

namespace {
template <class T>
void permute_row(T *row, int n, const std::vector<int> &order, std::vector<T> &scratch)
{
  scratch.assign(row, row + n);
  for (int q = 0; q < n; q++) row[q] = scratch[order[q]];
}
}    // namespace

void FixPDFamily::order_local_partners_first(int *local_first)
{
  const int nlocal = atom->nlocal;
  std::vector<int> order;
  std::vector<tagint> partners;
  std::vector<std::uint16_t> indices;
  std::vector<double> r0s, weights;
  std::vector<unsigned char> flags;
  for (int i = 0; i < nlocal; i++) {
    const int n = nbond[i];
    const tagint *p = partner[i];
    int k = 0;
    while (k < n && p[k] < nlocal) k++;
    int b = k;
    while (b < n && p[b] >= nlocal) b++;
    if (b == n) {
      // in order already
      local_first[i] = k;
      continue;
    }
    order.clear();
    for (b = 0; b < n; b++)
      if (p[b] < nlocal) order.push_back(b);
    local_first[i] = (int) order.size();
    for (b = 0; b < n; b++)
      if (p[b] >= nlocal) order.push_back(b);
    permute_row(partner[i], n, order, partners);
    if (use_table)
      permute_row(gindex[i], n, order, indices);
    else {
      permute_row(r0_direct[i], n, order, r0s);
      permute_row(weight_direct[i], n, order, weights);
      permute_row(nofail_direct[i], n, order, flags);
    }
  }
}

void FixPDFamily::set_nofail(int i, int b, bool on)
{
  if (use_table)
    gindex[i][b] = on ? (gindex[i][b] | NOFAIL_BIT) : (gindex[i][b] & ~NOFAIL_BIT);
  else
    nofail_direct[i][b] =
        on ? (nofail_direct[i][b] | DIRECT_NOFAIL) : (nofail_direct[i][b] & ~DIRECT_NOFAIL);
}

int FixPDFamily::setmask()
{
  return PRE_EXCHANGE | MIN_PRE_EXCHANGE | POST_NEIGHBOR | MIN_POST_NEIGHBOR | POST_RUN;
}

void FixPDFamily::set_exchange_size()
{
  maxexchange = values_per_node() + values_per_bond() * maxbond;
}

/* ---------------------------------------------------------------------- */

void FixPDFamily::init()
{
  if (!dynamic_cast<PDBondModel *>(force->pair))
    error->all(FLERR, "Fix PD_FAMILY requires a PDFRAC pair style (pd/bond)");
  if (!atom->peri_flag) error->all(FLERR, "Fix PD_FAMILY requires atom_style peri");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Fix PD_FAMILY requires an atom map, see atom_modify");
  if (!built_flag) PDFRAC_COMPAT::request_occasional_full_list(neighbor, this, instance_me);
}

void FixPDFamily::init_list(int, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   partners: local indices from reneighbouring to the next exchange, atom IDs otherwise
------------------------------------------------------------------------- */

void FixPDFamily::setup_pre_exchange()
{
  if (local_mode) to_tags();
}

void FixPDFamily::pre_exchange()
{
  // on one rank no atom leaves with its row: the rows keep their local indices, which stay
  // valid unless atoms move in memory (copy_arrays switches to IDs then); see post_neighbor
  if (local_mode && comm->nprocs > 1) to_tags();
}

void FixPDFamily::post_run()
{
  if (local_mode) to_tags();
}

void FixPDFamily::ensure_local()
{
  if (!local_mode) to_local();
}

// local indices are those of the last reneighbouring, whose IDs were kept: this works
// after atoms moved in memory too (another fix migrating, sorting, inserting atoms)
void FixPDFamily::to_tags()
{
  const tagint *tag = index_tags.data();
  for (int i = 0; i < atom->nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) partner[i][b] = tag[partner[i][b]];
  local_mode = false;
}

// with the partners as IDs, index_tags[i] is the ID node i had when they became IDs
void FixPDFamily::keep_own_tag(int i, tagint t)
{
  if ((int) index_tags.size() <= i) index_tags.resize(i + 1, 0);
  index_tags[i] = t;
}

void FixPDFamily::keep_index_tags()
{
  const int nall = atom->nlocal + atom->nghost;
  index_tags.assign(atom->tag, atom->tag + nall);
}

// the image of each partner closest to its node. A partner that no rank holds was deleted:
// its bonds are removed and counted as broken, and said; one that is not on this rank is an
// error
void FixPDFamily::to_local()
{
  check_ids_unchanged();
  const int nlocal = atom->nlocal;
  // only periodic images give one atom ID several local indices
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  std::vector<std::pair<int, int>> lost;
  std::vector<tagint> lost_tags;
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      int j = atom->map(partner[i][b]);
      if (j >= 0 && periodic) j = domain->closest_image(i, j);
      if (j < 0) {
        lost.push_back({i, b});
        lost_tags.push_back(partner[i][b]);
        j = i;    // harmless until the bond is removed or the error below
      }
      partner[i][b] = j;
    }
  local_mode = true;
  partners_renumbered();
  keep_index_tags();
  bigint lost_all = 0, mine = (bigint) lost.size();
  MPI_Allreduce(&mine, &lost_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (lost_all == 0) return;
  const bigint deleted = remove_bonds_to_deleted(lost, lost_tags);
  if (comm->me == 0 && deleted)
    error->warning(FLERR,
                   "Fix PD_FAMILY: {} bonds to deleted atoms removed; their nodes count them as "
                   "broken",
                   deleted);
  if (lost_all > deleted)
    error->all(FLERR,
               "Fix PD_FAMILY: {} intact bonds lost their partner node (it moved beyond the "
               "ghost cutoff {:.6g}): increase the neighbor skin or comm_modify cutoff, or, if "
               "the run went unstable, lower the timestep (now {:.3g} of the stable bound "
               "{:.6g})",
               lost_all - deleted, neighbor->cutneighmax,
               dt_stable > 0.0 ? update->dt / dt_stable : 0.0, dt_stable);
}

// partners are kept by atom ID: new IDs (delete_atoms with compress yes, reset_atom_ids)
// would bond nodes to strangers
void FixPDFamily::check_ids_unchanged()
{
  if (local_mode) return;
  bigint changed = 0, changed_all = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (nbond[i] && i < (int) index_tags.size() && index_tags[i] != atom->tag[i]) changed++;
  MPI_Allreduce(&changed, &changed_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (changed_all)
    error->all(FLERR,
               "Fix PD_FAMILY: {} nodes have other atom IDs than when their bonds were stored "
               "(delete_atoms with compress yes, which is its default, or reset_atom_ids): "
               "bonds are kept by atom ID, so use delete_atoms ... compress no and keep the IDs",
               changed_all);
}

// the lost partners that no rank holds (deleted) and the number of bonds to them, which are
// removed; the others stay lost
bigint FixPDFamily::remove_bonds_to_deleted(const std::vector<std::pair<int, int>> &lost,
                                            const std::vector<tagint> &lost_tags)
{
  // every rank says which of all the lost IDs it holds
  std::vector<double> mine;
  for (const tagint t : lost_tags) mine.push_back(ubuf(t).d);
  const std::vector<double> all = PDFRAC_NS::gather_on_all(world, mine);
  std::vector<int> held(all.size(), 0), held_all(all.size(), 0);
  for (size_t k = 0; k < all.size(); k++) {
    const int j = atom->map((tagint) ubuf(all[k]).i);
    held[k] = j >= 0 && j < atom->nlocal;
  }
  MPI_Allreduce(held.data(), held_all.data(), (int) all.size(), MPI_INT, MPI_MAX, world);
  std::unordered_map<tagint, bool> exists;
  for (size_t k = 0; k < all.size(); k++)
    exists[(tagint) ubuf(all[k]).i] = exists[(tagint) ubuf(all[k]).i] || held_all[k];
  // per row, in the order the rows were scanned (remove_bonds takes ascending indices)
  bigint removed = 0;
  std::vector<int> gone;
  for (size_t k = 0; k < lost.size();) {
    const int i = lost[k].first;
    gone.clear();
    for (; k < lost.size() && lost[k].first == i; k++)
      if (!exists[lost_tags[k]]) gone.push_back(lost[k].second);
    if (!gone.empty()) remove_bonds(i, gone.data(), (int) gone.size());
    removed += (bigint) gone.size();
  }
  if (removed) partners_renumbered();
  bigint removed_all = 0;
  MPI_Allreduce(&removed, &removed_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return removed_all;
}

/* ----------------------------------------------------------------------
   families are built once, from the configuration at the first setup
------------------------------------------------------------------------- */

void FixPDFamily::setup_post_neighbor()
{
  if (!built_flag) {
    build_families();
    built_flag = 1;
    fresh = true;
  } else
    to_local();
  apply_precracks_and_nofail();
}

void FixPDFamily::post_neighbor()
{
  if (local_mode && !indices_still_valid()) to_tags();
  if (!local_mode) to_local();
}

// the same node at every local and ghost index as at the last reneighbouring, and no
// periodic images (whose closest choice may change; z of a 2D run has none): the partners'
// indices hold
bool FixPDFamily::indices_still_valid() const
{
  if (domain->xperiodic || domain->yperiodic || (domain->dimension == 3 && domain->zperiodic))
    return false;
  const int nall = atom->nlocal + atom->nghost;
  if ((int) index_tags.size() != nall) return false;
  return std::equal(index_tags.begin(), index_tags.end(), atom->tag);
}

/* ---------------------------------------------------------------------- */

void FixPDFamily::build_families()
{
  auto model = dynamic_cast<PDBondModel *>(force->pair);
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

  neighbor->build_one(list);
  model->prepare_bonds();
  fibers = model->has_fiber_bonds();
  if (fibers) grow_arrays(atom->nmax);

  // first pass: count, to size the rows; second pass: store
  std::vector<int> count(atom->nlocal, 0);
  scan_candidate_bonds(model, [&](int i, int, double, double, int) { count[i]++; });
  int mymax = 0;
  for (int c : count) mymax = MAX(mymax, c);
  MPI_Allreduce(&mymax, &maxbond, 1, MPI_INT, MPI_MAX, world);

  // each bond's geometry first as an index into the distinct values found (per bond with
  // storage bond, or once there are too many); compress_geometry() makes the table. The
  // list's partner is the image within the horizon: the rows start with local indices.
  use_table = false;
  table.clear();
  build_indexed = model->geometry_storage() != PDBondModel::STORAGE_BOND;
  build_table.clear();
  build_lookup.clear();
  const int nlocal = atom->nlocal;
  allocate_rows(nlocal);
  set_exchange_size();

  double **x = atom->x;
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++) nbond[i] = nbroken[i] = 0;
  scan_candidate_bonds(model, [&](int i, int j, double r, double w, int kind) {
    const int b = nbond[i];
    partner[i][b] = j;
    nofail_direct[i][b] = kind == PDBondModel::BOND_FIBER ? DIRECT_FIBER : 0;
    std::uint32_t index = 0;
    if (build_indexed && !intern_build_geometry({type[i], type[j], r, w, kind}, index))
      expand_build_geometry();
    if (build_indexed)
      build_index[i][b] = index;
    else {
      r0_direct[i][b] = r;
      weight_direct[i][b] = w;
    }
    nbond[i] = b + 1;
  });
  local_mode = true;
  keep_index_tags();
  bigint mine = 0;
  for (int i = 0; i < nlocal; i++) mine += nbond[i];
  MPI_Allreduce(&mine, &nbond_total, 1, MPI_LMP_BIGINT, MPI_SUM, world);

  // the reference configuration, for pre-cracks and contact (compat pmb: as peri/pmb, the
  // x0 LAMMPS set at creation)
  double **x0 = atom->x0;
  if (!model->keeps_atom_x0()) {
    for (int i = 0; i < nlocal; i++)
      for (int d = 0; d < 3; d++) x0[i][d] = x[i][d];
    forward_array(x0[0], 3);
  }

  correct_grid_anisotropy(model);
  scale_bond_stiffness(model);
  compress_geometry();
  compute_family_volumes();
  dt_reference = 0.0;
  version++;
  partners_renumbered();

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
   (measured 1.5 % faster on a periodic block than the other way round).
------------------------------------------------------------------------- */

template <class Visit> void FixPDFamily::scan_candidate_bonds(PDBondModel *model, Visit visit)
{
  double **x = atom->x;
  double *vfrac = atom->vfrac;
  int *type = atom->type;
  double w;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
      const bool owner =
          xi[2] < 0.0 || (xi[2] == 0.0 && (xi[1] < 0.0 || (xi[1] == 0.0 && xi[0] < 0.0)));
      if (!owner) continue;
      const double r = sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      if (model->make_bond(type[i], type[j], xi, r, vfrac[i], vfrac[j], w))
        visit(i, j, r, w, PDBondModel::BOND_MATRIX);
      // a fiber bond is a second bond between the same nodes (Hu 2012 section 4.4)
      if (fibers && model->make_fiber_bond(i, j, xi, r, w))
        visit(i, j, r, w, PDBondModel::BOND_FIBER);
    }
  }
}

/* ----------------------------------------------------------------------
   the distinct (types, r0, weight) of all bonds on all ranks, in one table in the same
   (sorted) order everywhere, so an index means the same on every rank and in restarts.
   Values are compared bit for bit: the table changes nothing in the results.
------------------------------------------------------------------------- */

void FixPDFamily::compress_geometry()
{
  const int storage = dynamic_cast<PDBondModel *>(force->pair)->geometry_storage();
  if (storage == PDBondModel::STORAGE_BOND) return;
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  std::vector<Geometry> mine;
  bool overflow = false;
  if (build_indexed) {
    // the values still used (a weight scaled in the build left its old value unused)
    std::vector<char> used(build_table.size(), 0);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++) used[build_index[i][b]] = 1;
    for (size_t p = 0; p < build_table.size(); p++)
      if (used[p]) mine.push_back(build_table[p]);
    std::sort(mine.begin(), mine.end(), geometry_less);
    overflow = mine.size() > (size_t) kMaxTable;
  } else {
    // distinct values as they come (a grid has few), not one entry per bond
    std::set<Geometry, bool (*)(const Geometry &, const Geometry &)> distinct(geometry_less);
    for (int i = 0; i < nlocal && !overflow; i++)
      for (int b = 0; b < nbond[i]; b++) {
        distinct.insert(
            {type[i], type[partner[i][b]], r0_direct[i][b], weight_direct[i][b], kind(i, b)});
        if (distinct.size() > (size_t) kMaxTable) {
          overflow = true;
          break;
        }
      }
    mine.assign(distinct.begin(), distinct.end());
  }

  int too_many = overflow ? 1 : 0, any = 0;
  MPI_Allreduce(&too_many, &any, 1, MPI_INT, MPI_MAX, world);
  if (any && storage == PDBondModel::STORAGE_TABLE)
    error->all(FLERR,
               "Pair style pd/bond storage table: more than {} distinct bond geometries "
               "(types, length, weight); use storage auto or bond",
               kMaxTable);
  if (any) {
    expand_build_geometry();
    return;
  }

  // every rank gathers every rank's entries (5 doubles each) and merges them the same way
  std::vector<double> send;
  for (const auto &g : mine)
    send.insert(send.end(), {(double) g.itype, (double) g.jtype, g.r0, g.weight, (double) g.kind});
  const std::vector<double> recv = PDFRAC_NS::gather_on_all(world, send);
  std::vector<Geometry> all;
  for (size_t k = 0; k + 4 < recv.size(); k += 5)
    all.push_back({(int) recv[k], (int) recv[k + 1], recv[k + 2], recv[k + 3], (int) recv[k + 4]});
  std::sort(all.begin(), all.end(), geometry_less);
  all.erase(std::unique(all.begin(), all.end(), geometry_equal), all.end());
  if (all.size() > (size_t) kMaxTable && storage == PDBondModel::STORAGE_TABLE)
    error->all(FLERR,
               "Pair style pd/bond storage table: {} distinct bond geometries (types, length, "
               "weight), more than {}; use storage auto or bond",
               all.size(), kMaxTable);
  if (all.size() > (size_t) kMaxTable) {
    expand_build_geometry();
    return;
  }

  memory->create(gindex, nrows, MAX(maxbond, 1), "pd_family:geometry_index");
  auto entry = [&](const Geometry &g) {
    return 2 * (std::lower_bound(all.begin(), all.end(), g, geometry_less) - all.begin());
  };
  if (build_indexed) {
    // each value found once, not once per bond
    std::vector<std::uint16_t> to_table(build_table.size(), 0);
    for (const auto &g : mine) to_table[build_lookup.at(g)] = (std::uint16_t) entry(g);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++)
        gindex[i][b] = static_cast<std::uint16_t>(
            to_table[build_index[i][b]] + ((nofail_direct[i][b] & DIRECT_NOFAIL) ? NOFAIL_BIT : 0));
  } else
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++) {
        const Geometry g{type[i], type[partner[i][b]], r0_direct[i][b], weight_direct[i][b],
                         kind(i, b)};
        gindex[i][b] = static_cast<std::uint16_t>(
            entry(g) + ((nofail_direct[i][b] & DIRECT_NOFAIL) ? NOFAIL_BIT : 0));
      }
  release_build_geometry();
  memory->destroy(r0_direct);
  memory->destroy(weight_direct);
  memory->destroy(nofail_direct);
  r0_direct = weight_direct = nullptr;
  nofail_direct = nullptr;
  table.swap(all);
  use_table = true;
  set_exchange_size();
}

// the index of g among the distinct values of the build; false if there are too many
bool FixPDFamily::intern_build_geometry(const Geometry &g, std::uint32_t &index)
{
  const auto it = build_lookup.find(g);
  if (it != build_lookup.end()) {
    index = it->second;
    return true;
  }
  if (build_table.size() >= kMaxBuildTable) return false;
  index = (std::uint32_t) build_table.size();
  build_table.push_back(g);
  build_lookup.emplace(g, index);
  return true;
}

// from indices into the distinct values to per-bond length and weight (too many values)
void FixPDFamily::expand_build_geometry()
{
  if (!build_indexed) return;
  const int width = MAX(maxbond, 1);
  memory->create(r0_direct, nrows, width, "pd_family:r0");
  memory->create(weight_direct, nrows, width, "pd_family:weight");
  for (int i = 0; i < atom->nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      const Geometry &g = build_table[build_index[i][b]];
      r0_direct[i][b] = g.r0;
      weight_direct[i][b] = g.weight;
    }
  release_build_geometry();
}

void FixPDFamily::release_build_geometry()
{
  memory->destroy(build_index);
  build_index = nullptr;
  build_indexed = false;
  std::vector<Geometry>().swap(build_table);
  decltype(build_lookup)().swap(build_lookup);
}

void FixPDFamily::set_build_weight(int i, int b, double w)
{
  if (build_indexed) {
    Geometry g = build_table[build_index[i][b]];
    g.weight = w;
    std::uint32_t index = 0;
    if (intern_build_geometry(g, index)) {
      build_index[i][b] = index;
      return;
    }
    expand_build_geometry();
  }
  weight_direct[i][b] = w;
}

double FixPDFamily::bytes_per_bond() const
{
  return sizeof(tagint) +
         (use_table ? sizeof(std::uint16_t) : 2 * sizeof(double) + sizeof(unsigned char));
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
    if (model->corrects_grid_anisotropy(type[i])) any = 1;
  MPI_Allreduce(&any, &any_all, 1, MPI_INT, MPI_MAX, world);
  if (!any_all) return;

  const int nclass = model->scale_classes();
  const int nmax = atom->nmax;
  std::vector<double> full(nmax), num(nmax), den(nmax);
  auto matrix_sum = [&](std::vector<double> &sum, int moment) {
    sum_over_bonds(sum.data(), [&](int i, int j, int b) {
      if (this->kind(i, b) != PDBondModel::BOND_MATRIX) return 0.0;
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const double r = sqrt(dx * dx + dy * dy);
      const double wr = weight(i, b) * r0(i, b);
      if (moment == 0 || r == 0.0) return moment == 0 ? wr : 0.0;
      const double g = pdfrac::cubic_moment(dx, dy, r);
      return moment == 1 ? wr * g : wr * g * pdfrac::cos_4theta(dx, dy, r);
    });
  };
  matrix_sum(full, 0);
  matrix_sum(num, 1);
  matrix_sum(den, 2);

  // per class: the sums of its fullest families
  std::vector<double> fullest(nclass, 0.0), fullest_all(nclass, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const int c = model->scale_class(i);
    fullest[c] = MAX(fullest[c], full[i]);
  }
  MPI_Allreduce(fullest.data(), fullest_all.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  std::vector<double> nd(3 * nclass, 0.0), nd_all(3 * nclass, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const int c = model->scale_class(i);
    if (!model->corrects_grid_anisotropy(type[i]) || full[i] < (1.0 - 1.0e-9) * fullest_all[c])
      continue;
    nd[3 * c] += num[i];
    nd[3 * c + 1] += den[i];
    nd[3 * c + 2] += 1.0;
  }
  MPI_Allreduce(nd.data(), nd_all.data(), 3 * nclass, MPI_DOUBLE, MPI_SUM, world);

  std::vector<double> beta(nmax, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const int c = model->scale_class(i);
    if (model->corrects_grid_anisotropy(type[i]) && nd_all[3 * c + 2] > 0.0)
      beta[i] = pdfrac::isotropy_beta(nd_all[3 * c], nd_all[3 * c + 1]);
  }
  forward_array(beta.data(), 1);
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      if (this->kind(i, b) != PDBondModel::BOND_MATRIX) continue;
      const int j = (int) partner[i][b];
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const double r = sqrt(dx * dx + dy * dy);
      if (r > 0.0)
        set_build_weight(
            i, b, weight(i, b) * (1.0 + 0.5 * (beta[i] + beta[j]) * pdfrac::cos_4theta(dx, dy, r)));
    }
}

void FixPDFamily::scale_bond_stiffness(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  double **x = atom->x;
  const int nclass = model->scale_classes();
  for (int kind : {PDBondModel::BOND_MATRIX, PDBondModel::BOND_FIBER}) {
    if (!model->scales_bonds(kind)) continue;
    std::vector<double> sum(atom->nmax, 0.0);
    sum_over_bonds(sum.data(), [&](int i, int j, int b) {
      if (this->kind(i, b) != kind) return 0.0;
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
      return model->bond_stiffness(type[i], type[j], kind) * weight(i, b) * r0(i, b) *
             model->bond_alignment(i, j, kind, xi);
    });
    std::vector<double> mine(nclass, 0.0), fullest(nclass, 0.0);
    for (int i = 0; i < nlocal; i++) {
      const int c = model->scale_class(i);
      mine[c] = MAX(mine[c], sum[i]);
    }
    MPI_Allreduce(mine.data(), fullest.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
    std::vector<double> factor(atom->nmax, 0.0);
    for (int i = 0; i < nlocal; i++)
      factor[i] = model->family_scale(i, kind, sum[i], fullest[model->scale_class(i)]);
    forward_array(factor.data(), 1);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++)
        if (this->kind(i, b) == kind)
          set_build_weight(i, b, weight(i, b) * (0.5 * (factor[i] + factor[partner[i][b]])));
  }
}

/* ----------------------------------------------------------------------
   initial family volume of every node: bonds stored on either end contribute
------------------------------------------------------------------------- */

void FixPDFamily::compute_family_volumes()
{
  sum_over_bonds(vfamily0, [&](int i, int, int b) { return weight(i, b); });
  if (fibers)
    sum_over_bonds(vfiber0, [&](int i, int, int b) {
      return kind(i, b) == PDBondModel::BOND_FIBER ? weight(i, b) : 0.0;
    });
}

/* ----------------------------------------------------------------------
   pre-cracks break bonds that cross them; no-fail groups protect bonds.
   Both are idempotent, so they are applied at every setup.
------------------------------------------------------------------------- */

void FixPDFamily::apply_precracks_and_nofail()
{
  std::vector<FixPDPrecrack *> cracks;
  for (auto f : PDFRAC_COMPAT::fixes_by_style(modify, "pd/precrack"))
    cracks.push_back(static_cast<FixPDPrecrack *>(f));
  int nofail_bits = 0;
  for (auto f : PDFRAC_COMPAT::fixes_by_style(modify, "pd/nofail")) nofail_bits |= f->groupbit;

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
      PDFRAC_COMPAT::minimum_image(domain, xi[0], xi[1], xi[2]);
      const double q[3] = {x0[i][0] + xi[0], x0[i][1] + xi[1], x0[i][2] + xi[2]};
      for (auto crack : cracks)
        if (crack->cuts(mask[i], jmask, x0[i], q)) {
          gone.push_back(b);
          break;
        }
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
    if (comm->me == 0 && cut_all)
      utils::logmesg(lmp, "PD_FAMILY: {} bonds cut by pre-cracks\n", cut_all);
  }
}

/* ---------------------------------------------------------------------- */

void FixPDFamily::partners_renumbered()
{
  partner_version_++;
  broken_log.clear();
}

void FixPDFamily::node_damage(double *damage, double *intact, int kind_only, DamageCursor *cursor)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const bool since_last = cursor && built_flag && local_mode &&
                          cursor->partner_version == partner_version_ &&
                          cursor->log_generation == log_generation && cursor->nall == nall &&
                          cursor->kind == kind_only && cursor->logged <= broken_log.size();
  if (since_last) {
    damage_sums_since_last++;
    // the intact sums of the last call, less the bonds broken since (ghost ends onto owners)
    const double *vfrac = atom->vfrac;
    for (int k = nlocal; k < nall; k++) intact[k] = 0.0;
    // in node order: threads log their rows' bonds as they go
    std::vector<BrokenBond> since(broken_log.begin() + (long) cursor->logged, broken_log.end());
    std::sort(since.begin(), since.end(), [](const BrokenBond &a, const BrokenBond &b) {
      if (a.i != b.i) return a.i < b.i;
      if (a.j != b.j) return a.j < b.j;
      return a.kind != b.kind ? a.kind < b.kind : a.weight < b.weight;
    });
    for (const BrokenBond &e : since) {
      if (kind_only >= 0 && e.kind != kind_only) continue;
      intact[e.i] -= e.weight * vfrac[e.j];
      intact[e.j] -= e.weight * vfrac[e.i];
    }
    reverse_sum_array(intact);
  } else if (built_flag)
    sum_over_bonds(intact, [&](int i, int, int b) {
      return kind_only < 0 || kind(i, b) == kind_only ? weight(i, b) : 0.0;
    });
  if (cursor) {
    cursor->partner_version = partner_version_;
    cursor->log_generation = log_generation;
    cursor->nall = nall;
    cursor->kind = kind_only;
    cursor->logged = broken_log.size();
  }
  for (int i = 0; i < nlocal; i++) {
    double v0 = built_flag ? vfamily0[i] : 0.0;
    if (kind_only >= 0 && built_flag) {
      const double vf = fibers ? vfiber0[i] : 0.0;
      v0 = kind_only == PDBondModel::BOND_FIBER ? vf : vfamily0[i] - vf;
    }
    const double d = v0 > 0.0 ? 1.0 - intact[i] / v0 : 0.0;
    // the intact sum runs in another order than the initial one: round-off is not damage
    damage[i] = d > 1.0e-12 ? d : 0.0;
  }
}

bigint FixPDFamily::count_broken() const
{
  bigint mine = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++) mine += nbroken[i];
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return all;
}

double FixPDFamily::compute_vector(int n)
{
  if (n == 0) {
    bigint mine = 0, all = 0;
    for (int i = 0; i < atom->nlocal; i++) mine += nbond[i] + nbroken[i];
    MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    return (double) all;
  }
  if (n == 1) return (double) count_broken();
  return dt_stable;
}

double FixPDFamily::memory_usage()
{
  double bytes = (double) atom->nmax * (2 * sizeof(int) + (fibers ? 2 : 1) * sizeof(double));
  bytes += (double) nrows * MAX(maxbond, 1) * bytes_per_bond();
  bytes += (double) table.capacity() * sizeof(Geometry);
  bytes += (double) broken_log.capacity() * sizeof(BrokenBond);
  return bytes;
}

/* ---------------------------------------------------------------------- */

void FixPDFamily::grow_arrays(int nmax)
{
  memory->grow(nbond, nmax, "pd_family:nbond");
  memory->grow(nbroken, nmax, "pd_family:nbroken");
  memory->grow(vfamily0, nmax, "pd_family:vfamily0");
  // only models with fiber bonds keep their share of the family volume
  if (fibers) {
    const int had = vfiber0 ? grown_fiber : 0;
    memory->grow(vfiber0, nmax, "pd_family:vfiber0");
    for (int i = had; i < nmax; i++) vfiber0[i] = 0.0;
    grown_fiber = nmax;
  }
  for (int i = grown; i < nmax; i++) set_arrays(i);
  grown = MAX(grown, nmax);
}

void FixPDFamily::set_arrays(int i)
{
  nbond[i] = nbroken[i] = 0;
  vfamily0[i] = 0.0;
}

void FixPDFamily::copy_arrays(int i, int j, int)
{
  // atoms move in memory (sorting, deletion, migration): IDs from now on
  if (local_mode) to_tags();
  if (i < (int) index_tags.size()) keep_own_tag(j, index_tags[i]);
  nbond[j] = nbond[i];
  nbroken[j] = nbroken[i];
  vfamily0[j] = vfamily0[i];
  if (fibers) vfiber0[j] = vfiber0[i];
  if (!nbond[i]) return;
  ensure_rows(j + 1);
  const int n = nbond[i];
  memcpy(partner[j], partner[i], n * sizeof(tagint));
  if (use_table)
    memcpy(gindex[j], gindex[i], n * sizeof(std::uint16_t));
  else {
    memcpy(r0_direct[j], r0_direct[i], n * sizeof(double));
    memcpy(weight_direct[j], weight_direct[i], n * sizeof(double));
    memcpy(nofail_direct[j], nofail_direct[i], n * sizeof(unsigned char));
  }
}

/* ----------------------------------------------------------------------
   exchange and restart carry the same per-atom record:
   nbond, nbroken, vfamily0, then per bond: partner ID, geometry (index, or r0, weight and
   no-fail flag)
------------------------------------------------------------------------- */

int FixPDFamily::pack_exchange(int i, double *buf)
{
  if (local_mode) to_tags();
  return pack_exchange_ids(i, buf);
}

int FixPDFamily::unpack_exchange(int i, double *buf)
{
  if (local_mode) to_tags();
  int m = 0;
  nbond[i] = static_cast<int>(buf[m++]);
  nbroken[i] = static_cast<int>(buf[m++]);
  vfamily0[i] = buf[m++];
  if (fibers) vfiber0[i] = buf[m++];
  if (nbond[i]) ensure_rows(i + 1);
  // exchange and restart keep the atom IDs
  keep_own_tag(i, atom->tag[i]);
  for (int b = 0; b < nbond[i]; b++) {
    partner[i][b] = (tagint) ubuf(buf[m++]).i;
    if (use_table)
      gindex[i][b] = static_cast<std::uint16_t>(buf[m++]);
    else {
      r0_direct[i][b] = buf[m++];
      weight_direct[i][b] = buf[m++];
      nofail_direct[i][b] = static_cast<unsigned char>(buf[m++]);
    }
  }
  return m;
}

int FixPDFamily::pack_exchange_ids(int i, double *buf) const
{
  int m = 0;
  buf[m++] = nbond[i];
  buf[m++] = nbroken[i];
  buf[m++] = vfamily0[i];
  if (fibers) buf[m++] = vfiber0[i];
  for (int b = 0; b < nbond[i]; b++) {
    buf[m++] = ubuf(local_mode ? index_tags[partner[i][b]] : partner[i][b]).d;
    if (use_table)
      buf[m++] = gindex[i][b];
    else {
      buf[m++] = r0_direct[i][b];
      buf[m++] = weight_direct[i][b];
      buf[m++] = nofail_direct[i][b];
    }
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void FixPDFamily::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  // format: bit 0 table storage, bit 1 table entries with their bond kind (files before
  // fiber bonds have 4 values per entry), bit 2 the per-node records hold vfiber0
  const int format = (use_table ? 1 : 0) + 2 + (fibers ? 4 : 0);
  std::vector<double> list = {(double) built_flag, (double) maxbond,      (double) nbond_total,
                              (double) format,     (double) table.size(), dt_reference};
  for (const auto &g : table)
    list.insert(list.end(), {(double) g.itype, (double) g.jtype, g.r0, g.weight, (double) g.kind});
  int n = (int) (list.size() * sizeof(double));
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixPDFamily::restart(char *buf)
{
  auto list = (double *) buf;
  built_flag = static_cast<int>(list[0]);
  maxbond = static_cast<int>(list[1]);
  nbond_total = static_cast<bigint>(list[2]);
  const int format = static_cast<int>(list[3]);
  use_table = (format & 1) != 0;
  const int per_entry = (format & 2) ? 5 : 4;
  fibers = (format & 4) != 0;
  if (fibers) grow_arrays(atom->nmax);
  const int ntable = static_cast<int>(list[4]);
  dt_reference = list[5];
  table.clear();
  for (int k = 0; k < ntable; k++) {
    const double *g = list + 6 + per_entry * k;
    table.push_back({(int) g[0], (int) g[1], g[2], g[3], per_entry == 5 ? (int) g[4] : 0});
  }
  version++;
  partners_renumbered();
  local_mode = false;
  set_exchange_size();
  // rows are re-sized before the per-atom data is unpacked
  allocate_rows(atom->nlocal + 1);
}

int FixPDFamily::pack_restart(int i, double *buf)
{
  // write_restart during a run: IDs on the fly, the rows stay as they are
  if (local_mode) {
    const int m = pack_exchange_ids(i, buf + 1) + 1;
    buf[0] = m;
    return m;
  }
  // first value: the number of values for this atom, counting itself
  const int m = pack_exchange_ids(i, buf + 1) + 1;
  buf[0] = m;
  return m;
}

void FixPDFamily::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  unpack_exchange(nlocal, &extra[nlocal][m + 1]);
}

int FixPDFamily::size_restart(int nlocal)
{
  return 1 + values_per_node() + values_per_bond() * nbond[nlocal];
}

int FixPDFamily::maxsize_restart()
{
  return 1 + values_per_node() + values_per_bond() * maxbond;
}

/* ---------------------------------------------------------------------- */

void FixPDFamily::forward_array(double *values, int width)
{
  comm_array = values;
  comm_width = width;
  PDFRAC_COMPAT::forward_comm(comm, this);
}

void FixPDFamily::reverse_sum_array(double *values)
{
  comm_array = values;
  comm_width = 1;
  PDFRAC_COMPAT::reverse_comm(comm, this);
}

int FixPDFamily::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int d = 0; d < comm_width; d++) buf[m++] = comm_array[list_[k] * comm_width + d];
  return m;
}

void FixPDFamily::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int d = 0; d < comm_width; d++) comm_array[i * comm_width + d] = buf[m++];
}

int FixPDFamily::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) buf[m++] = comm_array[i];
  return m;
}

void FixPDFamily::unpack_reverse_comm(int n, int *list_, double *buf)
{
  for (int k = 0; k < n; k++) comm_array[list_[k]] += buf[k];
}
