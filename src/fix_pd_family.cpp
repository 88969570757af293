/* ----------------------------------------------------------------------
   PDFRAC: bond families (internal fix PD_FAMILY): the LAMMPS side of the fix - creation,
   init, the setup that builds the families, reneighbouring, output, per-atom arrays,
   exchange, restart and ghost communication. The rows and the geometry storage are in
   fix_pd_family_storage.cpp, the build in fix_pd_family_build.cpp (its lamina part in
   fix_pd_family_lamina.cpp), the checks of the input in fix_pd_family_checks.cpp.
------------------------------------------------------------------------- */

#include "fix_pd_family.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using pdfrac::PDBondModel;

/* ---------------------------------------------------------------------- */

FixPDFamily *FixPDFamily::find(Modify *modify)
{
  return dynamic_cast<FixPDFamily *>(pdfrac::compat::fix_by_id(modify, family_id()));
}

/* ---------------------------------------------------------------------- */

FixPDFamily::FixPDFamily(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), maxbond(0), nbond(nullptr), nbroken(nullptr), nfirst(nullptr),
    partner(nullptr), vfamily0(nullptr), vfiber0(nullptr), fresh(false), dt_stable(0.0),
    dt_reference(0.0), damage_sums_since_last(0), built_flag(0), grown(0), grown_fiber(0),
    state_sums(false), sum0(nullptr), grown_sum0(0), nrows(0), local_mode(false), list(nullptr),
    nbond_total(0), use_table(false), table_signature(0), gindex(nullptr), r0_direct(nullptr),
    weight_direct(nullptr), nofail_direct(nullptr), build_indexed(false), build_index(nullptr),
    build_ntypes(0), precrack_cut(0), rebuild_pending(false), version(0), partner_version_(0),
    fibers(false), log_generation(0), comm_array(nullptr), comm_width(1), comm_reverse_min(false)
{
  if (narg != 3) error->all(FLERR, "Illegal fix PD_FAMILY command: takes no arguments");
  // one set of families: a second fix would build and store them all again, and the pair
  // computes the bonds of only one. (A fix being replaced under its own ID is a null entry.)
  for (int k = 0; k < modify->nfix; k++) {
    auto other = dynamic_cast<FixPDFamily *>(modify->fix[k]);
    if (other && other != this)
      error->all(FLERR,
                 "Fix PD_FAMILY: fix {} would build the bond families a second time: fix {} "
                 "(style PD_FAMILY) holds them already. Fix PD_FAMILY is internal: pair_style "
                 "pd/bond creates it with ID PD_FAMILY; do not define it yourself",
                 id, other->id);
  }

  restart_global = 1;
  restart_peratom = 1;
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  comm_forward = 10;    // at most: a third moment in 3D (the patch-test correction)
  comm_reverse = 10;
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
  memory->destroy(nfirst);
  memory->destroy(vfamily0);
  memory->destroy(vfiber0);
  memory->destroy(sum0);
  free_rows();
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
  auto model = dynamic_cast<PDBondModel *>(force->pair);
  if (!model) error->all(FLERR, "Fix PD_FAMILY requires a PDFRAC pair style (pd/bond)");
  if (!atom->peri_flag) error->all(FLERR, "Fix PD_FAMILY requires atom_style peri");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Fix PD_FAMILY requires an atom map, see atom_modify");
  // the checks are for runs and minimizations: other commands call init() too (velocity,
  // write_restart), maybe before the input is complete. The pair's init_one has run, so its
  // cutoff and horizons are those of the run; LAMMPS's neighbor and comm init come after.
  rebuild_pending = false;
  if (update->whichflag != 0) {
    check_2d_plane(model);
    if (built_flag) rebuild_pending = horizons_changed(model);
    if (!built_flag || rebuild_pending) {
      check_neighbor_bins(model);
      check_node_volumes(model);
      if (!model->node_horizons()) check_build_memory(model);
    }
  }
  // a graded set finds its candidates itself (core/graded_search.h): a list at the largest
  // horizon would hold (delta_max / dx_min)^d partners of every fine node
  if ((!built_flag || rebuild_pending) && !model->node_horizons())
    pdfrac::compat::request_occasional_full_list(neighbor, this, instance_me);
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
  // a position made non-finite between runs (set, displace_atoms with a variable that
  // overflows) would crash LAMMPS's atom sorting and binning before any force is computed
  tagint bad = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (!(std::isfinite(atom->x[i][0]) && std::isfinite(atom->x[i][1]) &&
          std::isfinite(atom->x[i][2])) &&
        (bad == 0 || atom->tag[i] < bad))
      bad = atom->tag[i];
  tagint key = bad ? bad : MAXTAGINT, first = MAXTAGINT;
  MPI_Allreduce(&key, &first, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (first != MAXTAGINT)
    error->all(FLERR,
               "Fix PD_FAMILY: atom {} has a position that is not finite at the start of the "
               "run: check the commands that moved the nodes since the last run (set, "
               "displace_atoms, velocity with a variable)",
               first);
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

/* ----------------------------------------------------------------------
   families are built once, from the configuration at the first setup
------------------------------------------------------------------------- */

void FixPDFamily::setup_post_neighbor()
{
  bool built_now = false;
  if (!built_flag || rebuild_pending) {
    build_families(rebuild_pending);
    if (rebuild_pending && comm->me == 0)
      for (const auto &change : horizon_changes)
        utils::logmesg(lmp, "Fix PD_FAMILY: {}: families rebuilt\n", change);
    rebuild_pending = false;
    built_flag = 1;
    fresh = true;
    built_now = true;
  } else
    to_local();
  apply_precracks_and_nofail(built_now);
}

/* ----------------------------------------------------------------------
   the horizons of the build. The bonds' weights (partial volumes, kernel shape) and the
   family cutoff depend on the horizon; c0 and s0 are the pair's, from pair_coeff: a
   horizon changed between runs would give the old families the new c0 and s0 (8x lower
   energy for twice the horizon). Before any bond broke the families are built again at the
   new horizon (pre-cracks are applied again at every setup); after, the broken bonds cannot
   be carried over.
------------------------------------------------------------------------- */

void FixPDFamily::record_build_horizons(PDBondModel *model)
{
  const int n = atom->ntypes;
  build_ntypes = n;
  build_horizon.assign((size_t) (n + 1) * (n + 1), 0.0);
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) build_horizon[(size_t) i * (n + 1) + j] = model->horizon(i, j);
}

bool FixPDFamily::horizons_changed(PDBondModel *model)
{
  horizon_changes.clear();
  const int n = atom->ntypes;
  // unknown (a restart file from before the horizons were kept): nothing to compare
  if (build_horizon.empty() || build_ntypes != n) return false;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      const double was = build_horizon[(size_t) i * (n + 1) + j], now = model->horizon(i, j);
      if (was != now)
        horizon_changes.push_back(
            fmt::format("horizon of types {} {} changed from {} to {}", i, j, was, now));
    }
  if (horizon_changes.empty()) return false;
  const bigint broken = count_broken() - precrack_cut;
  if (broken > 0)
    error->all(FLERR,
               "Fix PD_FAMILY: {} after {} bonds broke: broken bonds cannot be carried to a "
               "new horizon. Give pair_coeff the horizon of the build again, or start anew "
               "with the new horizon: pair_style none, then pair_style pd/bond and pair_coeff, "
               "on a fresh data file (or a restart file written before the bonds broke)",
               horizon_changes.front(), broken);
  return true;
}

void FixPDFamily::post_neighbor()
{
  if (local_mode && !indices_still_valid()) to_tags();
  if (!local_mode) to_local(true);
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

double FixPDFamily::compute_vector(int n)
{
  if (n == 0) {
    bigint mine = 0, all = 0;
    for (int i = 0; i < atom->nlocal; i++) mine += nbond[i] + nbroken[i];
    MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    return (double) all;
  }
  if (n == 1) return (double) count_broken();
  if (n == 2) return dt_stable;
  // the sharp bound: Lanczos iterations, only when asked for (the pair keeps it)
  auto model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  return model ? model->sharp_timestep() : 0.0;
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
  memory->grow(nfirst, nmax, "pd_family:nfirst");
  memory->grow(vfamily0, nmax, "pd_family:vfamily0");
  // only models with fiber bonds keep their share of the family volume
  if (fibers) {
    const int had = vfiber0 ? grown_fiber : 0;
    memory->grow(vfiber0, nmax, "pd_family:vfiber0");
    for (int i = had; i < nmax; i++) vfiber0[i] = 0.0;
    grown_fiber = nmax;
  }
  if (state_sums) {
    const int had = sum0 ? grown_sum0 : 0;
    memory->grow(sum0, nmax, "pd_family:sum0");
    for (int i = had; i < nmax; i++) sum0[i] = 0.0;
    grown_sum0 = nmax;
  }
  for (int i = grown; i < nmax; i++) set_arrays(i);
  grown = MAX(grown, nmax);
}

void FixPDFamily::set_arrays(int i)
{
  nbond[i] = nbroken[i] = 0;
  nfirst[i] = -1;
  vfamily0[i] = 0.0;
}

void FixPDFamily::copy_arrays(int i, int j, int)
{
  // atoms move in memory (sorting, deletion, migration): IDs from now on
  if (local_mode) to_tags();
  if (i < (int) index_tags.size()) keep_own_tag(j, index_tags[i]);
  nbond[j] = nbond[i];
  nbroken[j] = nbroken[i];
  nfirst[j] = nfirst[i];
  vfamily0[j] = vfamily0[i];
  if (fibers) vfiber0[j] = vfiber0[i];
  if (state_sums) sum0[j] = sum0[i];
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
  nfirst[i] = -1;
  vfamily0[i] = buf[m++];
  if (fibers) vfiber0[i] = buf[m++];
  if (state_sums) sum0[i] = buf[m++];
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
  if (state_sums) buf[m++] = sum0[i];
  for (int b = 0; b < nbond[i]; b++) {
    buf[m++] = ubuf(partner_tag(i, b)).d;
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
  // fiber bonds have 4 values per entry), bit 2 the per-node records hold vfiber0, bit 3 the
  // horizons of the build follow the table (ntypes, ntypes^2 values, bonds cut by pre-cracks),
  // bit 4 the per-node records hold the model's family sum (after vfiber0), bit 5 the table
  // entries hold the partner's volume and the breaking horizon (7 values per entry) and
  // the nodes' checksum of them follows the table (two 32-bit halves)
  const bool horizons = !build_horizon.empty();
  const int format =
      (use_table ? 1 : 0) + 2 + (fibers ? 4 : 0) + (horizons ? 8 : 0) + (state_sums ? 16 : 0) + 32;
  std::vector<double> list = {(double) built_flag, (double) maxbond,      (double) nbond_total,
                              (double) format,     (double) table.size(), dt_reference};
  for (const auto &g : table)
    list.insert(list.end(), {(double) g.itype, (double) g.jtype, g.r0, g.weight, (double) g.kind,
                             g.vj, g.hbreak});
  list.push_back((double) (table_signature >> 32));
  list.push_back((double) (table_signature & 0xffffffffULL));
  if (horizons) {
    const int n = build_ntypes;
    list.push_back((double) n);
    for (int i = 1; i <= n; i++)
      for (int j = 1; j <= n; j++) list.push_back(build_horizon[(size_t) i * (n + 1) + j]);
    list.push_back((double) precrack_cut);
  }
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
  const int per_entry = (format & 32) ? 7 : (format & 2) ? 5 : 4;
  fibers = (format & 4) != 0;
  state_sums = (format & 16) != 0;
  if (fibers || state_sums) grow_arrays(atom->nmax);
  const int ntable = static_cast<int>(list[4]);
  dt_reference = list[5];
  table.clear();
  for (int k = 0; k < ntable; k++) {
    const double *g = list + 6 + per_entry * k;
    table.push_back({(int) g[0], (int) g[1], g[2], g[3], per_entry >= 5 ? (int) g[4] : 0,
                     per_entry == 7 ? g[5] : 0.0, per_entry == 7 ? g[6] : 0.0});
  }
  const double *after_table = list + 6 + per_entry * ntable;
  table_signature = 0;
  if (format & 32) {
    table_signature = ((std::uint64_t) after_table[0] << 32) | (std::uint64_t) after_table[1];
    after_table += 2;
  }
  // older files do not say the horizons of the build: a changed one is not detected then
  build_horizon.clear();
  build_ntypes = 0;
  precrack_cut = 0;
  if (format & 8) {
    const double *h = after_table;
    const int n = static_cast<int>(h[0]);
    build_ntypes = n;
    build_horizon.assign((size_t) (n + 1) * (n + 1), 0.0);
    for (int i = 1; i <= n; i++)
      for (int j = 1; j <= n; j++) build_horizon[(size_t) i * (n + 1) + j] = *++h;
    precrack_cut = static_cast<bigint>(*++h);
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
  pdfrac::compat::forward_comm(comm, this);
}

void FixPDFamily::reverse_sum_array(double *values, int width)
{
  comm_array = values;
  comm_width = width;
  pdfrac::compat::reverse_comm(comm, this);
}

void FixPDFamily::reverse_min_array(double *values)
{
  comm_array = values;
  comm_width = 1;
  comm_reverse_min = true;
  pdfrac::compat::reverse_comm(comm, this);
  comm_reverse_min = false;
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
  for (int i = first; i < first + n; i++)
    for (int d = 0; d < comm_width; d++) buf[m++] = comm_array[i * comm_width + d];
  return m;
}

void FixPDFamily::unpack_reverse_comm(int n, int *list_, double *buf)
{
  if (comm_reverse_min) {
    for (int k = 0; k < n; k++) comm_array[list_[k]] = MIN(comm_array[list_[k]], buf[k]);
    return;
  }
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int d = 0; d < comm_width; d++) comm_array[list_[k] * comm_width + d] += buf[m++];
}
