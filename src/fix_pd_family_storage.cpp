/* ----------------------------------------------------------------------
   PDFRAC: bond families (internal fix PD_FAMILY): the rows and the geometry storage - rows
   for local atoms, the bonds broken out of them, the order of their bonds, the partners as
   local indices or atom IDs, the geometry table the build compresses into (or the per-bond
   values), and the damage sums over the rows.
------------------------------------------------------------------------- */

#include "fix_pd_family.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "pdfrac_mpi.h"
#include "update.h"

#include <algorithm>
#include <set>

using namespace LAMMPS_NS;
using pdfrac::PDBondModel;

namespace {
bool geometry_less(const FixPDFamily::Geometry &a, const FixPDFamily::Geometry &b)
{
  if (a.itype != b.itype) return a.itype < b.itype;
  if (a.jtype != b.jtype) return a.jtype < b.jtype;
  if (a.r0 != b.r0) return a.r0 < b.r0;
  if (a.weight != b.weight) return a.weight < b.weight;
  if (a.kind != b.kind) return a.kind < b.kind;
  if (a.vj != b.vj) return a.vj < b.vj;
  return a.hbreak < b.hbreak;
}

bool geometry_equal(const FixPDFamily::Geometry &a, const FixPDFamily::Geometry &b)
{
  return a.itype == b.itype && a.jtype == b.jtype && a.r0 == b.r0 && a.weight == b.weight &&
         a.kind == b.kind && a.vj == b.vj && a.hbreak == b.hbreak;
}

// distinct values the build keeps before it stores them per bond (a 2-byte index): twice
// the table's limit, room for the values that scaling replaces
constexpr std::size_t kMaxBuildTable = 1 << 16;
// bonds broken between two renumberings that node_damage subtracts one by one (24 MB)
constexpr std::size_t kMaxBrokenLog = 1 << 20;
}    // namespace

std::size_t FixPDFamily::GeometryHash::operator()(const Geometry &g) const
{
  const std::size_t h = std::hash<double>()(g.r0) * 0x9e3779b97f4a7c15ULL;
  return h ^ (std::hash<double>()(g.weight) + (std::size_t) g.itype * 0x100000001b3ULL +
              (std::size_t) g.jtype * 0x1000193ULL + (std::size_t) g.kind +
              std::hash<double>()(g.vj) * 31 + std::hash<double>()(g.hbreak) * 0x5bd1e995ULL);
}

bool FixPDFamily::GeometryEqual::operator()(const Geometry &a, const Geometry &b) const
{
  return geometry_equal(a, b);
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
    if (!build_indexed || nofail_direct)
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
  // one part only: each replaced by the row's last bond (a split row is split no more, so
  // its second part's IDs become local indices first)
  if (local_mode && holds_id(i, nbond[i] - 1)) {
    for (int k = nfirst[i]; k < nbond[i]; k++) partner[i][k] = partner_local(i, k);
    nfirst[i] = -1;
  }
  int split = 0;
  remove_bonds(i, b, n, &split);
  nfirst[i] = -1;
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
        broken_log.push_back({i, partner_local(i, b[k]), kind(i, b[k]), weight(i, b[k])});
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

int FixPDFamily::partition_row(int i, const unsigned char *second)
{
  if (!use_table) return -1;
  const int n = nbond[i];
  int k = 0;
  while (k < n && !second[k]) k++;
  int b = k;
  while (b < n && second[b]) b++;
  if (b == n) return nfirst[i] = k;
  std::vector<int> order;
  for (b = 0; b < n; b++)
    if (!second[b]) order.push_back(b);
  const int first = (int) order.size();
  for (b = 0; b < n; b++)
    if (second[b]) order.push_back(b);
  std::vector<tagint> partners;
  std::vector<std::uint16_t> indices;
  permute_row(partner[i], n, order, partners);
  permute_row(gindex[i], n, order, indices);
  return nfirst[i] = first;
}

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
    nfirst[i] = -1;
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
  // (after the build: the table, or the per-bond flags)
  if (use_table)
    gindex[i][b] = on ? (gindex[i][b] | NOFAIL_BIT) : (gindex[i][b] & ~NOFAIL_BIT);
  else
    nofail_direct[i][b] =
        on ? (nofail_direct[i][b] | DIRECT_NOFAIL) : (nofail_direct[i][b] & ~DIRECT_NOFAIL);
}

// the partners as local indices, from atom IDs if they are IDs now
void FixPDFamily::ensure_local()
{
  if (!local_mode)
    to_local();
  else if (second_ids)
    second_parts_to_local();
}

int FixPDFamily::partner_local(int i, int b) const
{
  if (!holds_id(i, b)) return (int) partner[i][b];
  const int j = atom->map(partner[i][b]);
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  return j >= 0 && periodic ? domain->closest_image(i, j) : j;
}

// local indices are those of the last reneighbouring, whose IDs were kept: this works
// after atoms moved in memory too (another fix migrating, sorting, inserting atoms)
void FixPDFamily::to_tags()
{
  const tagint *tag = index_tags.data();
  for (int i = 0; i < atom->nlocal; i++) {
    const int end = second_ids && nfirst[i] >= 0 ? nfirst[i] : nbond[i];
    for (int b = 0; b < end; b++) partner[i][b] = tag[partner[i][b]];
  }
  local_mode = false;
  second_ids = false;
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

template <class From, class To>
void FixPDFamily::map_ids(From from, To to, std::vector<std::pair<int, int>> &lost,
                          std::vector<tagint> &lost_tags)
{
  // only periodic images give one atom ID several local indices
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  for (int i = 0; i < atom->nlocal; i++) {
    const int end = to(i);
    for (int b = from(i); b < end; b++) {
      int j = atom->map(partner[i][b]);
      if (j >= 0 && periodic) j = domain->closest_image(i, j);
      if (j < 0) {
        lost.push_back({i, b});
        lost_tags.push_back(partner[i][b]);
        j = i;    // harmless until the bond is removed or the error in resolve_lost
      }
      partner[i][b] = j;
    }
  }
}

// the second parts may keep IDs when an ID is one node of the row's reach: no periodic
// box shorter than two ghost cutoffs (where a node could bond two images of one atom)
bool FixPDFamily::may_keep_second_ids() const
{
  if (!keep_second_ids || !use_table) return false;
  for (int d = 0; d < domain->dimension; d++)
    if (domain->periodicity[d] && domain->prd[d] <= 2.0 * neighbor->cutneighmax) return false;
  return true;
}

// the image of each partner closest to its node. A partner that no rank holds was deleted:
// its bonds are removed and counted as broken, and said; one that is not on this rank is an
// error
void FixPDFamily::to_local(bool first_parts_only)
{
  check_ids_unchanged();
  const bool keep = first_parts_only && may_keep_second_ids();
  std::vector<std::pair<int, int>> lost;
  std::vector<tagint> lost_tags;
  map_ids([](int) { return 0; },
          [this, keep](int i) { return keep && nfirst[i] >= 0 ? nfirst[i] : nbond[i]; }, lost,
          lost_tags);
  local_mode = true;
  second_ids = keep;
  partners_renumbered();
  keep_index_tags();
  resolve_lost(lost, lost_tags);
}

// the second parts' IDs as local indices too (a compute or a step of the rows alone reads
// them): the same partners, so node_damage's log of broken bonds stays valid
void FixPDFamily::second_parts_to_local()
{
  std::vector<std::pair<int, int>> lost;
  std::vector<tagint> lost_tags;
  map_ids([this](int i) { return nfirst[i] >= 0 ? nfirst[i] : nbond[i]; },
          [this](int i) { return nbond[i]; }, lost, lost_tags);
  second_ids = false;
  resolve_lost(lost, lost_tags);
}

void FixPDFamily::resolve_lost(const std::vector<std::pair<int, int>> &lost,
                               const std::vector<tagint> &lost_tags)
{
  bigint lost_all = 0, mine = (bigint) lost.size();
  MPI_Allreduce(&mine, &lost_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (lost_all == 0) return;
  const bigint deleted = remove_bonds_to_deleted(lost, lost_tags);
  if (comm->me == 0 && deleted)
    error->warning(FLERR,
                   "Fix PD_FAMILY: {} bonds to deleted atoms removed; their nodes count them as "
                   "broken",
                   deleted);
  // between runs LAMMPS may hold no ghost atoms (the balance command weighing the atoms):
  // a compute that needs the partners cannot be evaluated there
  bigint ghosts = atom->nghost, ghosts_all = 0;
  MPI_Allreduce(&ghosts, &ghosts_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (lost_all > deleted && update->whichflag == 0 && ghosts_all == 0 && comm->nprocs > 1)
    error->all(FLERR,
               "Fix PD_FAMILY: the bonds' partners on other processors are not there now (no "
               "ghost atoms between runs, e.g. in a balance command's weight variable): a "
               "compute that reads the bonds cannot be evaluated here; keep its values in fix "
               "store/state during a run and weigh by those (see compute pd/bonds/atom)");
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
  const std::vector<double> all = pdfrac::gather_on_all(world, mine);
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
   the distinct (types, r0, weight) of all bonds on all ranks, in one table in the same
   (sorted) order everywhere, so an index means the same on every rank and in restarts.
   Values are compared bit for bit: the table changes nothing in the results.
------------------------------------------------------------------------- */

void FixPDFamily::compress_geometry()
{
  const auto model = dynamic_cast<PDBondModel *>(force->pair);
  const int storage = model->geometry_storage();
  if (storage == PDBondModel::STORAGE_BOND) return;
  const int nlocal = atom->nlocal;
  const double *node_h = model->node_horizons();
  std::vector<Geometry> mine;
  const bool overflow = distinct_local_geometries(mine);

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
    send.insert(send.end(), {(double) g.itype, (double) g.jtype, g.r0, g.weight, (double) g.kind,
                             g.vj, g.hbreak});
  const std::vector<double> recv = pdfrac::gather_on_all(world, send);
  std::vector<Geometry> all;
  for (size_t k = 0; k + 6 < recv.size(); k += 7)
    all.push_back({(int) recv[k], (int) recv[k + 1], recv[k + 2], recv[k + 3], (int) recv[k + 4],
                   recv[k + 5], recv[k + 6]});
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

  auto entry = [&](const Geometry &g) {
    return 2 * (std::lower_bound(all.begin(), all.end(), g, geometry_less) - all.begin());
  };
  if (build_indexed) {
    // each value found once, not once per bond; the build's rows of indices become the
    // table's (both 2 bytes: no second copy at the build's peak)
    std::vector<std::uint16_t> to_table(build_table.size(), 0);
    for (const auto &g : mine) to_table[build_lookup.at(g)] = (std::uint16_t) entry(g);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++)
        build_index[i][b] = static_cast<std::uint16_t>(to_table[build_index[i][b]] +
                                                       (nofail(i, b) ? NOFAIL_BIT : 0));
    std::swap(gindex, build_index);
  } else {
    memory->create(gindex, nrows, MAX(maxbond, 1), "pd_family:geometry_index");
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++) {
        const Geometry g = bond_geometry(model, node_h, i, partner[i][b], r0_direct[i][b],
                                         weight_direct[i][b], kind(i, b));
        gindex[i][b] = static_cast<std::uint16_t>(
            entry(g) + ((nofail_direct[i][b] & DIRECT_NOFAIL) ? NOFAIL_BIT : 0));
      }
  }
  release_build_geometry();
  memory->destroy(r0_direct);
  memory->destroy(weight_direct);
  memory->destroy(nofail_direct);
  r0_direct = weight_direct = nullptr;
  nofail_direct = nullptr;
  table.swap(all);
  use_table = true;
  table_signature = node_h ? partner_signature() : 0;
  set_exchange_size();
}

// the distinct geometries of this rank's bonds, sorted, into mine; true if they are more
// than the table holds
bool FixPDFamily::distinct_local_geometries(std::vector<Geometry> &mine)
{
  const int nlocal = atom->nlocal;
  const auto model = dynamic_cast<PDBondModel *>(force->pair);
  const double *node_h = model->node_horizons();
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
        distinct.insert(bond_geometry(model, node_h, i, partner[i][b], r0_direct[i][b],
                                      weight_direct[i][b], kind(i, b)));
        if (distinct.size() > (size_t) kMaxTable) {
          overflow = true;
          break;
        }
      }
    mine.assign(distinct.begin(), distinct.end());
  }
  return overflow;
}

FixPDFamily::Geometry FixPDFamily::bond_geometry(const PDBondModel *model, const double *node_h,
                                                 int i, int j, double r0, double w, int kind) const
{
  const int *type = atom->type;
  Geometry g{type[i], type[j], r0, w, kind, 0.0, 0.0};
  if (node_h) {
    g.vj = atom->vfrac[j];
    g.hbreak = model->graded_break_horizon(node_h[i], node_h[j]);
  }
  return g;
}

// per node (ID, volume, horizon); 0 on sets without per-node horizons
std::uint64_t FixPDFamily::partner_signature() const
{
  const double *node_h = dynamic_cast<PDBondModel *>(force->pair)->node_horizons();
  if (!node_h) return 0;
  pdfrac::NodeChecksum sum;
  for (int i = 0; i < atom->nlocal; i++)
    sum.add_node((std::uint64_t) atom->tag[i], {atom->vfrac[i], node_h[i]});
  const std::uint64_t all = sum.all(world);
  // (0 is kept for "none")
  return all ? all : 1;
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
  ensure_direct_flags();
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

// a table's build that falls back to per-bond storage: the flags, each bond's kind from its
// geometry
void FixPDFamily::ensure_direct_flags()
{
  if (nofail_direct) return;
  memory->create(nofail_direct, nrows, MAX(maxbond, 1), "pd_family:nofail");
  for (int i = 0; i < atom->nlocal; i++)
    for (int b = 0; b < nbond[i]; b++)
      nofail_direct[i][b] = kind(i, b) == PDBondModel::BOND_FIBER ? DIRECT_FIBER : 0;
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
      build_index[i][b] = (std::uint16_t) index;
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
