/* ----------------------------------------------------------------------
   PDFRAC: bond families (internal fix PD_FAMILY): the checks of the input before a build
   (2D plane, neighbor bins, node volumes, the memory of the build) and of what the build
   saw (nodes at one position, node volumes against node distances, nodes without bonds),
   each an ERROR (or WARNING) on all ranks that names the cause.
------------------------------------------------------------------------- */

#include "fix_pd_family.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "math_const.h"
#include "neighbor.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"
#include "pdfrac_mpi.h"

#include <cfloat>
#include <cmath>
#include <cstdio>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#include <unistd.h>
#endif

using namespace LAMMPS_NS;
using MathConst::MY_PI;
using pdfrac::PDBondModel;

namespace {
// LAMMPS's bins (nbin_standard.cpp, 29 Sep 2021 to 4 Jul 2026): "Cannot use neighbor bins -
// box size << cutoff" when the bin size it wants exceeds the bin it gets by this factor
constexpr double kCutToBinRatio = 100.0;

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

  double all[6], vall[2], box[3];
  bool shrunk[3];
  box_after_reset(all, vall, box, shrunk);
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

// the box that setup's reset_box will make (box: its extent along each axis, shrunk: a
// shrink-wrapped side), the extents of the nodes (all: -min and max along each axis) and
// their volumes (vall: -min and max)
void FixPDFamily::box_after_reset(double *all, double *vall, double *box, bool *shrunk)
{
  double **x = atom->x;
  double ext[6] = {-DBL_MAX, -DBL_MAX, -DBL_MAX, -DBL_MAX, -DBL_MAX, -DBL_MAX};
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
  MPI_Allreduce(vrange, vall, 2, MPI_DOUBLE, MPI_MAX, world);

  const double *small = domain->*DomainMargin::margin();
  const double minlo[3] = {domain->minxlo, domain->minylo, domain->minzlo};
  const double minhi[3] = {domain->minxhi, domain->minyhi, domain->minzhi};
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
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
  // (a graded set: each node's own horizon)
  const double *node_h = model->node_horizons();
  for (int i = 0; i < nlocal; i++) {
    if (!(model->node_spacing(vfrac[i]) > (node_h ? node_h[i] : reach[type[i]]))) continue;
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
    pdfrac::compat::minimum_image(domain, d[0], d[1], d[2]);
    near = MIN(near, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  MPI_Allreduce(&near, &near_all, 1, MPI_DOUBLE, MPI_MIN, world);
  const std::string nearest = near_all == DBL_MAX
                                  ? std::string("there is no other node")
                                  : fmt::format("its nearest node is {:.6g} away", sqrt(near_all));
  const double volume = all[3], spacing = model->node_spacing(volume);
  const int itype = (int) all[4];
  double horizon = 0.0, mine_h = 0.0;
  for (int i = 0; i < nlocal; i++)
    if (atom->tag[i] == first) mine_h = node_h ? node_h[i] : reach[itype];
  MPI_Allreduce(&mine_h, &horizon, 1, MPI_DOUBLE, MPI_MAX, world);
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

  double vmin_all = DBL_MAX;
  const std::vector<double> picked = build_memory_samples(vmin_all);
  double neigh_max = 0.0, neigh_mean = 0.0, stored_max = 0.0;
  count_sample_neighbors(picked, neigh_max, neigh_mean, stored_max);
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
  check_build_memory_room(list_bytes, row_bytes, neigh_max, stored_max);
}

// the sample positions of check_build_memory (x, y, z each): each rank's node nearest the
// centre of the body, its top node and its node of the smallest volume, at most 64 in all;
// vmin_all: the smallest node volume
std::vector<double> FixPDFamily::build_memory_samples(double &vmin_all)
{
  const int nlocal = atom->nlocal;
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
  vmin_all = DBL_MAX;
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
  std::vector<double> samples = pdfrac::gather_on_all(world, mine);
  // at most 64 samples, spread over the ranks
  const int ncand = (int) samples.size() / 3;
  const int stride = (ncand + 63) / 64;
  std::vector<double> picked;
  for (int k = 0; k < ncand; k += MAX(stride, 1))
    picked.insert(picked.end(), samples.begin() + 3 * k, samples.begin() + 3 * k + 3);
  return picked;
}

// over the samples: the most and the mean number of nodes within the neighbor cutoff of a
// sample, and the most bonds a sample would store
void FixPDFamily::count_sample_neighbors(const std::vector<double> &picked, double &neigh_max,
                                         double &neigh_mean, double &stored_max)
{
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const double rc = force->pair->cutforce;
  const double cut = rc + neighbor->skin;
  double **x = atom->x;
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
      pdfrac::compat::minimum_image(domain, xi[0], xi[1], xi[2]);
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
  neigh_max = neigh_mean = stored_max = 0.0;
  for (int s = 0; s < ns; s++) {
    const double full = count_all[2 * s] - 1.0;    // not itself
    neigh_max = MAX(neigh_max, full);
    neigh_mean += full / ns;
    stored_max = MAX(stored_max, count_all[2 * s + 1]);
  }
}

// the bytes of the build (list_bytes + row_bytes, plus 10 %) summed over the ranks of each
// host, against what the host can hold now, and each rank's against its room under its
// address-space limit (ulimit -v)
void FixPDFamily::check_build_memory_room(double list_bytes, double row_bytes, double neigh_max,
                                          double stored_max)
{
  const int dim = domain->dimension;
  const double cut = force->pair->cutforce + neighbor->skin;
  const double bytes = 1.1 * (list_bytes + row_bytes);
  double physical, available;
  machine_memory(physical, available);
  const double room = address_space_room();
  const std::vector<double> me = {(double) host_hash(), bytes,    room, available, physical,
                                  list_bytes,           row_bytes};
  const std::vector<double> ranks = pdfrac::gather_on_all(world, me);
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
