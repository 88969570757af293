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
#include "math_const.h"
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
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#include <unistd.h>
#endif

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_PI;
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

// LAMMPS's bins (nbin_standard.cpp, 29 Sep 2021 to 4 Jul 2026): "Cannot use neighbor bins -
// box size << cutoff" when the bin size it wants exceeds the bin it gets by this factor
constexpr double kCutToBinRatio = 100.0;

// two nodes closer than this fraction of the node spacing are one node given twice
constexpr double kDuplicateFraction = 1.0e-9;

// Domain::small, the margin a shrink-wrapped boundary keeps around the atoms, is protected:
// a pointer to it taken in a derived class is a pointer to Domain's member
struct DomainMargin : Domain {
  static double (Domain::*margin())[3] { return &DomainMargin::small; }
};

// ID and value of the entry with the smallest ID over all ranks (0: none); value from the
// rank that holds it. Collective.
void smallest_tag(MPI_Comm world, tagint mine, const double *value, int nvalue, tagint &tag,
                  double *value_all)
{
  tagint key = mine > 0 ? mine : MAXTAGINT;
  MPI_Allreduce(&key, &tag, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  std::vector<double> v(nvalue, 0.0);
  if (tag != MAXTAGINT && key == tag)
    for (int k = 0; k < nvalue; k++) v[k] = value[k];
  if (nvalue) MPI_Allreduce(v.data(), value_all, nvalue, MPI_DOUBLE, MPI_SUM, world);
  if (tag == MAXTAGINT) tag = 0;
}

double gigabytes(double bytes)
{
  return bytes / (1024.0 * 1024.0 * 1024.0);
}

// this machine's memory in bytes: physical, and what can be allocated now (Linux
// MemAvailable; physical elsewhere); 0 if unknown
void machine_memory(double &physical, double &available)
{
  physical = available = 0.0;
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && size > 0) physical = available = (double) pages * (double) size;
#endif
#if defined(__linux__)
  if (FILE *fp = fopen("/proc/meminfo", "r")) {
    char line[256];
    while (fgets(line, sizeof(line), fp)) {
      double kb = 0.0;
      if (sscanf(line, "MemAvailable: %lf kB", &kb) == 1) {
        available = kb * 1024.0;
        break;
      }
    }
    fclose(fp);
  }
#endif
}

// room left under this process's address-space limit (ulimit -v), in bytes; -1: no limit
double address_space_room()
{
#if defined(__linux__)
  struct rlimit rl;
  if (getrlimit(RLIMIT_AS, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return -1.0;
  double used = 0.0;
  if (FILE *fp = fopen("/proc/self/statm", "r")) {
    double pages = 0.0;
    if (fscanf(fp, "%lf", &pages) == 1) used = pages * (double) sysconf(_SC_PAGESIZE);
    fclose(fp);
  }
  return MAX((double) rl.rlim_cur - used, 0.0);
#else
  return -1.0;
#endif
}

std::uint32_t host_hash()
{
  char name[MPI_MAX_PROCESSOR_NAME + 1] = {0};
  int len = 0;
  MPI_Get_processor_name(name, &len);
  std::uint32_t h = 2166136261u;
  for (int k = 0; k < len; k++) h = (h ^ (unsigned char) name[k]) * 16777619u;
  return h;
}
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

FixPDFamily *FixPDFamily::find(Modify *modify)
{
  return dynamic_cast<FixPDFamily *>(PDFRAC_COMPAT::fix_by_id(modify, family_id()));
}

/* ---------------------------------------------------------------------- */

FixPDFamily::FixPDFamily(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), maxbond(0), nbond(nullptr), nbroken(nullptr), partner(nullptr),
    vfamily0(nullptr), vfiber0(nullptr), fresh(false), dt_stable(0.0), dt_reference(0.0),
    damage_sums_since_last(0), built_flag(0), grown(0), grown_fiber(0), nrows(0), local_mode(false),
    list(nullptr), nbond_total(0), use_table(false), gindex(nullptr), r0_direct(nullptr),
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
      check_build_memory(model);
    }
  }
  if (!built_flag || rebuild_pending)
    PDFRAC_COMPAT::request_occasional_full_list(neighbor, this, instance_me);
}

/* ----------------------------------------------------------------------
   2D nodes lie on z = 0. The 2D bond forces ignore z, so a node off the plane got a
   reference length (the 3D distance) that no in-plane state matches: an undeformed plate
   under stress. The owner rule takes z first, so it also stored whole families on one node.
   Exactly 0 is not demanded: |z| up to 1e-12 of the node spacing, as converted or rotated
   coordinates in data files leave, changes a bond length by 1e-24 of itself, far below
   round-off, and the 2D scan takes xi_z = 0, so such a z changes nothing at all.
------------------------------------------------------------------------- */

void FixPDFamily::check_2d_plane(PDBondModel *model)
{
  if (domain->dimension != 2) return;
  double **x = atom->x;
  double **x0 = atom->x0;
  const double *vfrac = atom->vfrac;
  const bool check_x0 = model->keeps_atom_x0() && x0;
  tagint bad = 0;
  double what[2] = {0.0, 0.0};    // z, and 1 if it is x0's z
  for (int i = 0; i < atom->nlocal; i++) {
    const double tol = 1.0e-12 * model->node_spacing(vfrac[i]);
    const bool off_x = fabs(x[i][2]) > tol;
    const bool off_x0 = check_x0 && fabs(x0[i][2]) > tol;
    if ((off_x || off_x0) && (bad == 0 || atom->tag[i] < bad)) {
      bad = atom->tag[i];
      what[0] = off_x ? x[i][2] : x0[i][2];
      what[1] = off_x ? 0.0 : 1.0;
    }
  }
  tagint first = 0;
  double all[2];
  smallest_tag(world, bad, what, 2, first, all);
  if (!first) return;
  if (all[1] == 0.0)
    error->all(FLERR,
               "Fix PD_FAMILY: atom {} is at z = {} in a 2D simulation; 2D nodes must lie on "
               "z = 0 (set group all z 0, or fix the data file)",
               first, all[0]);
  error->all(FLERR,
             "Fix PD_FAMILY: atom {} has its reference position x0 at z = {} in a 2D simulation "
             "(compat pmb keeps the x0 of create_atoms or read_data); 2D nodes must lie on "
             "z = 0: fix the data file",
             first, all[0]);
}

double FixPDFamily::largest_horizon(PDBondModel *model, int itype) const
{
  double d = 0.0;
  for (int j = 1; j <= atom->ntypes; j++) d = MAX(d, model->horizon(itype, j));
  return d;
}

/* ----------------------------------------------------------------------
   LAMMPS's neighbor bins fail with "Cannot use neighbor bins - box size << cutoff" when a
   box extent is below 1/100 of the bin size (half the neighbor cutoff): nbin_standard.cpp
   takes nbin = max(1, (int) (extent / binsize)) bins (1 along z in 2D) and stops if
   binsize * nbin / extent > 100. The same test here, with the box that setup's reset_box
   will make (shrink-wrapped sides at the atoms, plus Domain's margin), names the cause.
------------------------------------------------------------------------- */

void FixPDFamily::check_neighbor_bins(PDBondModel *model)
{
  if (neighbor->style != Neighbor::BIN || domain->triclinic || atom->natoms == 0) return;
  const int dim = domain->dimension;
  const double cutforce = force->pair->cutforce;
  const double skin = neighbor->skin;
  const double cut = cutforce + skin;
  double binsize = neighbor->binsizeflag ? neighbor->binsize_user : 0.5 * cut;

  double **x = atom->x;
  double ext[6] = {-DBL_MAX, -DBL_MAX, -DBL_MAX, -DBL_MAX, -DBL_MAX, -DBL_MAX}, all[6];
  double vrange[2] = {-DBL_MAX, -DBL_MAX};    // -min V, max V
  for (int i = 0; i < atom->nlocal; i++) {
    for (int d = 0; d < 3; d++) {
      ext[2 * d] = MAX(ext[2 * d], -x[i][d]);
      ext[2 * d + 1] = MAX(ext[2 * d + 1], x[i][d]);
    }
    vrange[0] = MAX(vrange[0], -atom->vfrac[i]);
    vrange[1] = MAX(vrange[1], atom->vfrac[i]);
  }
  MPI_Allreduce(ext, all, 6, MPI_DOUBLE, MPI_MAX, world);
  double vall[2];
  MPI_Allreduce(vrange, vall, 2, MPI_DOUBLE, MPI_MAX, world);

  const double *small = domain->*DomainMargin::margin();
  const double minlo[3] = {domain->minxlo, domain->minylo, domain->minzlo};
  const double minhi[3] = {domain->minxhi, domain->minyhi, domain->minzhi};
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  double box[3];
  bool shrunk[3];
  for (int d = 0; d < 3; d++) {
    double lo = domain->boxlo[d], hi = domain->boxhi[d];
    shrunk[d] = false;
    if (!periodic[d]) {
      const int *b = domain->boundary[d];
      if (b[0] == 2) lo = -all[2 * d] - small[d];
      if (b[0] == 3) lo = MIN(-all[2 * d] - small[d], minlo[d]);
      if (b[1] == 2) hi = all[2 * d + 1] + small[d];
      if (b[1] == 3) hi = MAX(all[2 * d + 1] + small[d], minhi[d]);
      shrunk[d] = b[0] >= 2 || b[1] >= 2;
    }
    box[d] = hi - lo;
  }
  if (binsize == 0.0) binsize = box[0];

  const char *axis = "xyz";
  for (int d = 0; d < 3; d++) {
    const int nbin = (dim == 2 && d == 2) ? 1 : MAX(1, (int) (box[d] / binsize));
    if (!(binsize * nbin > kCutToBinRatio * box[d])) continue;

    double horizon = 0.0;
    for (int t = 1; t <= atom->ntypes; t++) horizon = MAX(horizon, largest_horizon(model, t));
    const double vmax = vall[1], spacing = model->node_spacing(vmax);
    const double spacing_min = model->node_spacing(-vall[0]);
    const double span = all[2 * d] + all[2 * d + 1];
    std::string cause;
    if (neighbor->binsizeflag && neighbor->binsize_user > 0.5 * cut)
      cause = fmt::format("The bin size {:.6g} of neigh_modify binsize is the cause: remove it, "
                          "or give one of about half the cutoff",
                          neighbor->binsize_user);
    else if (skin > cutforce)
      cause = fmt::format("The skin {:.6g} is most of it (the default skin of units metal and "
                          "real is 2 distance units): give a skin of a fraction of the horizon, "
                          "e.g. 'neighbor {:.3g} bin'",
                          skin, 0.25 * horizon);
    else if (spacing > horizon)
      cause = fmt::format(
          "The node spacing {:.6g} implied by the largest node volume {:.6g} is larger than "
          "the horizon: node volumes must be dx^3 in 3D, dx^2 x thickness in 2D (create_atoms "
          "leaves volume 1; set group ... volume)",
          spacing, vmax);
    else if (box[d] < 0.5 * spacing_min && dim == 2 && d == 2)
      cause = fmt::format("A 2D box needs a z extent of at least {:.3g}: create it with z from "
                          "about -{:.3g} to {:.3g} (half the node spacing)",
                          binsize / kCutToBinRatio, 0.5 * spacing_min, 0.5 * spacing_min);
    else if (box[d] < 0.5 * spacing_min && shrunk[d])
      cause = fmt::format("The nodes span only {:.6g} along {} in a shrink-wrapped box (a "
                          "single node, or all nodes on one line or plane): give the box a "
                          "fixed extent along {} (boundary f), or use 'neighbor {:.3g} nsq'",
                          span, axis[d], axis[d], skin);
    else if (box[d] < 0.5 * spacing_min)
      cause = fmt::format("The box is only {:.6g} along {}: make it at least the node spacing",
                          box[d], axis[d]);
    else
      cause = fmt::format("The horizon {:.6g} is {:.3g} times the box extent along {}: check "
                          "pair_coeff's delta (distance units of the box; typically 3 node "
                          "spacings, here about {:.3g})",
                          horizon, horizon / box[d], axis[d], 3.0 * spacing_min);
    error->all(FLERR,
               "Fix PD_FAMILY: the neighbor cutoff {:.6g} (family cutoff {:.6g}: horizon up to "
               "{:.6g}, node spacing {:.6g} from the largest node volume {:.6g}; plus the skin "
               "{:.6g}) is too large for the box extent {:.6g} along {}, so LAMMPS would stop "
               "with 'Cannot use neighbor bins - box size << cutoff'. {}",
               cut, cutforce, horizon, spacing, vmax, skin, box[d], axis[d], cause);
  }
}

/* ----------------------------------------------------------------------
   a node's volume sets its node spacing (model->node_spacing), and with it the family
   cutoff of every node (HHB: horizon + half the largest spacing). A spacing above the
   horizon is never meant: either the volume does not fit the node distances (create_atoms
   leaves volume 1), or the horizon is below the node spacing. The nearest node of the first
   such node (smallest ID) tells which, at O(N) once.
------------------------------------------------------------------------- */

void FixPDFamily::check_node_volumes(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  const double *vfrac = atom->vfrac;
  const int *type = atom->type;
  double **x = atom->x;
  std::vector<double> reach(atom->ntypes + 1, 0.0);
  for (int t = 1; t <= atom->ntypes; t++) reach[t] = largest_horizon(model, t);
  tagint bad = 0;
  bigint nbad = 0;
  double what[5] = {0, 0, 0, 0, 0};    // position, volume, type
  for (int i = 0; i < nlocal; i++) {
    if (!(model->node_spacing(vfrac[i]) > reach[type[i]])) continue;
    nbad++;
    if (bad == 0 || atom->tag[i] < bad) {
      bad = atom->tag[i];
      what[0] = x[i][0];
      what[1] = x[i][1];
      what[2] = x[i][2];
      what[3] = vfrac[i];
      what[4] = type[i];
    }
  }
  tagint first = 0;
  double all[5];
  smallest_tag(world, bad, what, 5, first, all);
  if (!first) return;
  bigint nbad_all = 0;
  MPI_Allreduce(&nbad, &nbad_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);

  // its nearest node, over all ranks
  double near = DBL_MAX, near_all = DBL_MAX;
  for (int i = 0; i < nlocal; i++) {
    if (atom->tag[i] == first) continue;
    double d[3] = {x[i][0] - all[0], x[i][1] - all[1], x[i][2] - all[2]};
    PDFRAC_COMPAT::minimum_image(domain, d[0], d[1], d[2]);
    near = MIN(near, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  MPI_Allreduce(&near, &near_all, 1, MPI_DOUBLE, MPI_MIN, world);
  const std::string nearest = near_all == DBL_MAX
                                  ? std::string("there is no other node")
                                  : fmt::format("its nearest node is {:.6g} away", sqrt(near_all));
  const double volume = all[3], spacing = model->node_spacing(volume);
  const int itype = (int) all[4];
  const double horizon = reach[itype];
  const std::string others =
      nbad_all > 1 ? fmt::format("; {} such nodes in all", nbad_all) : std::string();
  if (near_all != DBL_MAX && spacing > 2.0 * sqrt(near_all))
    error->all(FLERR,
               "Fix PD_FAMILY: atom {} has volume {:.6g}, which implies a node spacing of {:.6g}, "
               "more than its horizon {:.6g}, while {}{}; node volumes must fit the node "
               "distances, dx^3 in 3D, dx^2 x thickness in 2D (set group ... volume; "
               "create_atoms leaves volume 1)",
               first, volume, spacing, horizon, nearest, others);
  error->all(FLERR,
             "Fix PD_FAMILY: the horizon {:.6g} of atom {} (type {}) is below its node spacing "
             "{:.6g} (from its volume {:.6g}; {}{}): the horizon must exceed the node spacing "
             "(typically delta = 3 dx)",
             horizon, first, itype, spacing, volume, nearest, others);
}

void FixPDFamily::init_list(int, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   the memory of a build, before it starts. The occasional full list holds every node
   within the neighbor cutoff R of each node, and the rows of the build are rectangular:
   nrows x (most bonds stored on one node) x (partner 4 + build index 4 + flags 1 + table
   index 2 bytes at the peak). Where nodes fill a ball of radius R, a node has about
   ball(R) / (node spacing)^dim partners (a disc in 2D, the volume over the thickness);
   with a horizon of the body's size, all nodes, and the top node stores them all. The
   counts are taken exactly at a few sample nodes (the one nearest the centre of the body,
   the top one, and each rank's node of the smallest volume), at O(N) per sample.

   Why it segfaulted (40,000 nodes, 1 m horizon, neighbor nsq, neigh_modify one 50000):
   LAMMPS's MyPage returns a null chunk when a page cannot be allocated, and NPair's builds
   write the neighbors through it before they check the page's status. The same happens when
   a node has more neighbors than neigh_modify one (the writes run past the page). Both are
   refused here before the list is built.
------------------------------------------------------------------------- */

void FixPDFamily::check_build_memory(PDBondModel *model)
{
  const bigint natoms = atom->natoms;
  if (natoms < 2) return;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const double rc = force->pair->cutforce;
  const double cut = rc + neighbor->skin;
  double **x = atom->x;
  const double *vfrac = atom->vfrac;

  // samples: local candidates of each rank, gathered on all
  double sum[4] = {0, 0, 0, 0}, sum_all[4];
  double vmin = DBL_MAX;
  for (int i = 0; i < nlocal; i++) {
    for (int d = 0; d < 3; d++) sum[d] += x[i][d];
    sum[3] += 1.0;
    vmin = MIN(vmin, vfrac[i]);
  }
  MPI_Allreduce(sum, sum_all, 4, MPI_DOUBLE, MPI_SUM, world);
  double vmin_all = DBL_MAX;
  MPI_Allreduce(&vmin, &vmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
  const double centre[3] = {sum_all[0] / sum_all[3], sum_all[1] / sum_all[3],
                            sum_all[2] / sum_all[3]};
  auto above = [](const double *a, const double *b) {
    if (a[2] != b[2]) return a[2] > b[2];
    if (a[1] != b[1]) return a[1] > b[1];
    return a[0] > b[0];
  };
  std::vector<double> mine;
  if (nlocal) {
    int central = 0, top = 0, densest = 0;
    double best = DBL_MAX;
    for (int i = 0; i < nlocal; i++) {
      const double d2 = (x[i][0] - centre[0]) * (x[i][0] - centre[0]) +
                        (x[i][1] - centre[1]) * (x[i][1] - centre[1]) +
                        (x[i][2] - centre[2]) * (x[i][2] - centre[2]);
      if (d2 < best) {
        best = d2;
        central = i;
      }
      if (above(x[i], x[top])) top = i;
      if (vfrac[i] < vfrac[densest]) densest = i;
    }
    for (int i : {central, top, densest}) mine.insert(mine.end(), {x[i][0], x[i][1], x[i][2]});
  }
  std::vector<double> samples = PDFRAC_NS::gather_on_all(world, mine);
  // at most 64 samples, spread over the ranks
  const int ncand = (int) samples.size() / 3;
  const int stride = (ncand + 63) / 64;
  std::vector<double> picked;
  for (int k = 0; k < ncand; k += MAX(stride, 1))
    picked.insert(picked.end(), samples.begin() + 3 * k, samples.begin() + 3 * k + 3);
  const int ns = (int) picked.size() / 3;

  // per sample: nodes within the neighbor cutoff (the sample itself included), and the
  // nodes within the family cutoff that it would store (the owner rule of the scan)
  std::vector<double> count(2 * ns, 0.0), count_all(2 * ns, 0.0);
  const double cut2 = cut * cut, rc2 = rc * rc;
  for (int s = 0; s < ns; s++) {
    const double *p = &picked[3 * s];
    double full = 0.0, owned = 0.0;
    for (int i = 0; i < nlocal; i++) {
      double xi[3] = {x[i][0] - p[0], x[i][1] - p[1], x[i][2] - p[2]};
      PDFRAC_COMPAT::minimum_image(domain, xi[0], xi[1], xi[2]);
      if (dim == 2) xi[2] = 0.0;
      const double r2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
      if (r2 > cut2) continue;
      full += 1.0;
      const bool owns =
          xi[2] < 0.0 || (xi[2] == 0.0 && (xi[1] < 0.0 || (xi[1] == 0.0 && xi[0] < 0.0)));
      if (r2 <= rc2 && owns) owned += 1.0;
    }
    count[2 * s] = full;
    count[2 * s + 1] = owned;
  }
  if (ns) MPI_Allreduce(count.data(), count_all.data(), 2 * ns, MPI_DOUBLE, MPI_SUM, world);
  double neigh_max = 0.0, neigh_mean = 0.0, stored_max = 0.0;
  for (int s = 0; s < ns; s++) {
    const double full = count_all[2 * s] - 1.0;    // not itself
    neigh_max = MAX(neigh_max, full);
    neigh_mean += full / ns;
    stored_max = MAX(stored_max, count_all[2 * s + 1]);
  }
  // the ball (disc) of radius R over the smallest node volume, for the message
  const double h = model->node_spacing(vmin_all);
  const double ball =
      dim == 2 ? MY_PI * cut * cut / (h * h) : 4.0 / 3.0 * MY_PI * cut * cut * cut / (h * h * h);
  const double ball_capped = MIN(ball, (double) natoms - 1.0);

  if (neigh_max > neighbor->oneatom)
    error->all(FLERR,
               "Fix PD_FAMILY: a node has {:.0f} nodes within the neighbor cutoff {:.6g} (family "
               "cutoff {:.6g} + skin {:.6g}; about {:.0f} from the {} of that radius over the "
               "smallest node volume {:.6g}), more than the {} a node may have in a neighbor "
               "list (neigh_modify one): raise it, e.g. 'neigh_modify one {:.0f} page {:.0f}', "
               "or check the horizon and the node volumes",
               neigh_max, cut, rc, neighbor->skin, ball_capped, dim == 2 ? "disc" : "ball",
               vmin_all, neighbor->oneatom, 1.2 * neigh_max + 1, 12.0 * neigh_max + 10);

  // bytes of this rank: the list and the rows at the peak of the build, plus 10 % for the
  // allocator and the rest of the process (measured: 22.8 GB for 40,000 nodes with a 1 m
  // horizon, against 22.4 GB of list and rows)
  const double per_slot =
      (double) sizeof(tagint) + sizeof(std::uint32_t) + 1.0 + sizeof(std::uint16_t);
  const double list_bytes = (double) nlocal * neigh_mean * sizeof(int);
  const double row_bytes = (double) (nlocal + 16) * stored_max * per_slot;
  const double bytes = 1.1 * (list_bytes + row_bytes);

  // summed over the ranks of each host, against what the host can hold now, and each rank's
  // room under its address-space limit (ulimit -v)
  double physical, available;
  machine_memory(physical, available);
  const double room = address_space_room();
  const std::vector<double> me = {(double) host_hash(), bytes,    room, available, physical,
                                  list_bytes,           row_bytes};
  const std::vector<double> ranks = PDFRAC_NS::gather_on_all(world, me);
  const int nrec = (int) me.size(), nprocs = (int) ranks.size() / nrec;
  for (int p = 0; p < nprocs; p++) {
    const double *r = &ranks[nrec * p];
    if (r[2] >= 0.0 && r[1] > r[2])
      error->all(FLERR,
                 "Fix PD_FAMILY: building the bond families needs about {:.3g} GB on rank {} "
                 "(neighbor list {:.3g} GB and family rows {:.3g} GB, plus 10 %: up to {:.0f} "
                 "nodes within the neighbor cutoff {:.6g} of a node, {:.0f} bonds stored on "
                 "one), more than "
                 "the {:.3g} GB left under its address-space limit (ulimit -v): lower the "
                 "horizon, use more MPI ranks, or raise the limit",
                 gigabytes(r[1]), p, gigabytes(r[5]), gigabytes(r[6]), neigh_max, cut, stored_max,
                 gigabytes(r[2]));
    double host = 0.0;
    int nhost = 0;
    for (int q = 0; q < nprocs; q++)
      if (ranks[nrec * q] == r[0]) {
        host += ranks[nrec * q + 1];
        nhost++;
      }
    if (r[3] > 0.0 && host > r[3])
      error->all(FLERR,
                 "Fix PD_FAMILY: building the bond families needs about {:.3g} GB on the host "
                 "of rank {} ({} ranks; neighbor list and family rows of up to {:.0f} nodes "
                 "within the neighbor cutoff {:.6g} of a node, {:.0f} bonds stored on one), more "
                 "than the {:.3g} GB of memory available there ({:.3g} GB physical): lower the "
                 "horizon (the family grows as its {}) or the nodes per host",
                 gigabytes(host), p, nhost, neigh_max, cut, stored_max, gigabytes(r[3]),
                 gigabytes(r[4]), dim == 2 ? "square" : "cube");
  }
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

void FixPDFamily::build_families(bool from_reference)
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
  std::vector<double> xnow;
  if (from_reference) xnow = move_to_reference_positions();

  model->prepare_bonds();
  fibers = model->has_fiber_bonds();
  if (fibers) grow_arrays(atom->nmax);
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
    PDFRAC_COMPAT::minimum_image(domain, u[0], u[1], u[2]);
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
   what the first pass of the build saw: two nodes at one position (the owner rule stores
   none of their bonds, r0 = 0 has no stretch), and node volumes that do not fit the node
   distances (the node spacing from the volume sets the partial volumes and the family
   cutoff of all nodes). On grids (sq, sc, hex: HHB's rule) the spacing is the nearest
   distance; fcc and bcc lattices and jittered or graded sets stay well within a factor 2.
------------------------------------------------------------------------- */

void FixPDFamily::check_nearest_nodes(PDBondModel *model, const std::vector<double> &nearest,
                                      tagint dup_lo, tagint dup_hi)
{
  // the pair with the smallest lower ID, then the smallest higher one; its position from
  // the owner of the lower ID
  tagint lo = 0;
  double hi_all = 0.0;
  smallest_tag(world, dup_lo, nullptr, 0, lo, nullptr);
  if (lo) {
    double mine = (dup_lo == lo) ? (double) dup_hi : DBL_MAX;
    MPI_Allreduce(&mine, &hi_all, 1, MPI_DOUBLE, MPI_MIN, world);
    double where[3] = {0, 0, 0}, where_all[3];
    const int i = atom->map(lo);
    if (i >= 0 && i < atom->nlocal)
      for (int d = 0; d < 3; d++) where[d] = atom->x[i][d];
    MPI_Allreduce(where, where_all, 3, MPI_DOUBLE, MPI_SUM, world);
    error->all(FLERR,
               "Fix PD_FAMILY: atoms {} and {} are at the same position ({:.8g}, {:.8g}, {:.8g}): "
               "each node "
               "must be given once (create_atoms twice over one region, or overlapping "
               "lattices; delete_atoms overlap removes the copies)",
               lo, (tagint) hi_all, where_all[0], where_all[1], where_all[2]);
  }

  const double *vfrac = atom->vfrac;
  bigint off = 0;
  tagint first = 0;
  double what[3] = {0, 0, 0};    // volume, spacing, nearest distance
  for (int i = 0; i < atom->nlocal; i++) {
    if (nearest[i] == DBL_MAX) continue;
    const double spacing = model->node_spacing(vfrac[i]);
    if (spacing <= 2.0 * nearest[i] && nearest[i] <= 2.0 * spacing) continue;
    off++;
    if (first == 0 || atom->tag[i] < first) {
      first = atom->tag[i];
      what[0] = vfrac[i];
      what[1] = spacing;
      what[2] = nearest[i];
    }
  }
  bigint off_all = 0;
  MPI_Allreduce(&off, &off_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  tagint first_all = 0;
  double all[3];
  smallest_tag(world, first, what, 3, first_all, all);
  if (off_all && comm->me == 0)
    error->warning(FLERR,
                   "Fix PD_FAMILY: {} nodes have a node spacing from their volume that differs "
                   "from the distance to their nearest node by more than a factor 2 (first: atom "
                   "{}, volume {:.6g}, spacing {:.6g}, nearest node {:.6g} away): check the node "
                   "volumes (set group ... volume; create_atoms leaves volume 1)",
                   off_all, first_all, all[0], all[1], all[2]);
}

/* ----------------------------------------------------------------------
   nodes without any bond move freely (and a body without bonds has a stable time step of
   0, which 'timestep $(0.8*f_PD_FAMILY[3])' would take)
------------------------------------------------------------------------- */

void FixPDFamily::check_families_not_empty(PDBondModel *model, const std::vector<double> &nearest)
{
  if (atom->natoms == 0) return;
  const int nlocal = atom->nlocal;
  bigint lonely = 0;
  tagint first = 0;
  double what[2] = {0, 0};    // nearest distance, horizon
  double near_min = DBL_MAX, vmax = 0.0;
  for (int i = 0; i < nlocal; i++) {
    near_min = MIN(near_min, nearest[i]);
    vmax = MAX(vmax, atom->vfrac[i]);
    if (vfamily0[i] > 0.0) continue;
    lonely++;
    if (first == 0 || atom->tag[i] < first) {
      first = atom->tag[i];
      what[0] = nearest[i] == DBL_MAX ? -1.0 : nearest[i];
      what[1] = largest_horizon(model, atom->type[i]);
    }
  }
  bigint lonely_all = 0;
  MPI_Allreduce(&lonely, &lonely_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (lonely_all == 0) return;
  tagint first_all = 0;
  double all[2];
  smallest_tag(world, first, what, 2, first_all, all);
  auto distance = [](double d) {
    return d < 0.0 || d == DBL_MAX ? std::string("none within the neighbor cutoff")
                                   : fmt::format("{:.6g}", d);
  };
  if (nbond_total == 0) {
    double near_all = DBL_MAX, vmax_all = 0.0;
    MPI_Allreduce(&near_min, &near_all, 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(&vmax, &vmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
    double horizon = 0.0;
    for (int t = 1; t <= atom->ntypes; t++) horizon = MAX(horizon, largest_horizon(model, t));
    error->all(FLERR,
               "Fix PD_FAMILY: no node has a bond partner within its horizon (largest horizon "
               "{:.6g}, node spacing from the node volumes {:.6g}, nearest node distance {}): "
               "the horizon must exceed the node spacing (typically delta = 3 dx)",
               horizon, model->node_spacing(vmax_all), distance(near_all));
  }
  if (comm->me == 0)
    error->warning(FLERR,
                   "Fix PD_FAMILY: {} nodes have no bond partner within their horizon and move "
                   "freely (first: atom {}, horizon {:.6g}, nearest node {})",
                   lonely_all, first_all, all[1], distance(all[0]));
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

template <class Visit, class Each>
void FixPDFamily::scan_candidate_bonds(PDBondModel *model, Visit visit, Each each)
{
  double **x = atom->x;
  double *vfrac = atom->vfrac;
  int *type = atom->type;
  double w;
  // 2D nodes lie on z = 0 to round-off (check_2d_plane): xi_z = 0 keeps such z out of the
  // owner rule and the lengths
  const double zon = domain->dimension == 2 ? 0.0 : 1.0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], zon * (x[j][2] - x[i][2])};
      each(i, j, xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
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

void FixPDFamily::apply_precracks_and_nofail(bool built_now)
{
  std::vector<FixPDPrecrack *> cracks;
  for (auto f : PDFRAC_COMPAT::fixes_by_style(modify, "pd/precrack"))
    cracks.push_back(static_cast<FixPDPrecrack *>(f));
  // a fix applied for the first time counts the bonds of each of its cracks (each crack on
  // its own, so that one behind another is not idle)
  std::vector<std::vector<bigint>> counts(cracks.size());
  for (size_t c = 0; c < cracks.size(); c++)
    if (cracks[c]->needs_report()) counts[c].assign(cracks[c]->ngeometries(), 0);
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
  // fiber bonds have 4 values per entry), bit 2 the per-node records hold vfiber0, bit 3 the
  // horizons of the build follow the table (ntypes, ntypes^2 values, bonds cut by pre-cracks)
  const bool horizons = !build_horizon.empty();
  const int format = (use_table ? 1 : 0) + 2 + (fibers ? 4 : 0) + (horizons ? 8 : 0);
  std::vector<double> list = {(double) built_flag, (double) maxbond,      (double) nbond_total,
                              (double) format,     (double) table.size(), dt_reference};
  for (const auto &g : table)
    list.insert(list.end(), {(double) g.itype, (double) g.jtype, g.r0, g.weight, (double) g.kind});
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
  // older files do not say the horizons of the build: a changed one is not detected then
  build_horizon.clear();
  build_ntypes = 0;
  precrack_cut = 0;
  if (format & 8) {
    const double *h = list + 6 + per_entry * ntable;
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
  PDFRAC_COMPAT::forward_comm(comm, this);
}

void FixPDFamily::reverse_sum_array(double *values)
{
  comm_array = values;
  comm_width = 1;
  PDFRAC_COMPAT::reverse_comm(comm, this);
}

void FixPDFamily::reverse_min_array(double *values)
{
  comm_array = values;
  comm_width = 1;
  comm_reverse_min = true;
  PDFRAC_COMPAT::reverse_comm(comm, this);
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
  for (int i = first; i < first + n; i++) buf[m++] = comm_array[i];
  return m;
}

void FixPDFamily::unpack_reverse_comm(int n, int *list_, double *buf)
{
  if (comm_reverse_min) {
    for (int k = 0; k < n; k++) comm_array[list_[k]] = MIN(comm_array[list_[k]], buf[k]);
    return;
  }
  for (int k = 0; k < n; k++) comm_array[list_[k]] += buf[k];
}
