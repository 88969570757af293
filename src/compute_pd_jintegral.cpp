/* ----------------------------------------------------------------------
   PDFRAC: compute pd/jintegral
   J = int_C W n1 dS - 1/2 sum_{i in R} sum_{j not in R} f_ij . (g_i + g_j) V_i V_j / t
   (Hu, Ha, Bobaru & Silling 2012, seed eq. 3.18). Both terms are sums over nodes and bonds
   of the ranks that own them, reduced at the end; ghost nodes get their sums and
   gradients by communication, so any number of ranks gives the same J.
------------------------------------------------------------------------- */

#include "compute_pd_jintegral.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "pd_bond_force.h"
#include "pdfrac_compat.h"
#include "pdfrac_parse.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {
// columns of the per-node bond sums
enum {
  SUM_W,
  SUM_D1,
  SUM_D2,
  SUM_ND,
  SUM_K11,
  SUM_K12,
  SUM_K22,
  SUM_B11,
  SUM_B12,
  SUM_B21,
  SUM_B22,
  NSUMS
};
enum { COMM_SUMS, COMM_GRAD };

const char cite_jintegral[] =
    "compute pd/jintegral (PDFRAC): doi:10.1007/s10704-012-9725-z\n\n"
    "@Article{HuHaBobaruSilling2012,\n"
    " author = {W. Hu and Y. D. Ha and F. Bobaru and S. A. Silling},\n"
    " title = {The formulation and computation of the nonlocal {J}-integral in bond-based "
    "peridynamics},\n"
    " journal = {International Journal of Fracture}, year = 2012, volume = 176, pages = "
    "{195--206}\n}\n\n";

// distance from (x, y) to the boundary of the rectangle
double distance_to_contour(const pdfrac::Contour &c, double x, double y)
{
  const double dx = std::max({c.xlo - x, 0.0, x - c.xhi});
  const double dy = std::max({c.ylo - y, 0.0, y - c.yhi});
  if (dx > 0.0 || dy > 0.0) return std::sqrt(dx * dx + dy * dy);
  return std::min({x - c.xlo, c.xhi - x, y - c.ylo, c.yhi - y});
}
}    // namespace

ComputePDJIntegral::ComputePDJIntegral(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), direction{{1.0, 0.0}}, spacing(0.0), radius(0.0), spacing_set(false),
    radius_set(false), gradient(GRADIENT_AUTO), warned_no_gradient(false), family(nullptr),
    model(nullptr), thickness(1.0), node_spacing(0.0), horizon(0.0), band(0.0), graded(false),
    nmax(0), sums(nullptr), grad(nullptr), near(nullptr), comm_mode(COMM_SUMS)
{
  if (lmp->citeme) lmp->citeme->add(cite_jintegral);
  if (domain->dimension != 2)
    error->all(FLERR, "Compute pd/jintegral: the J-integral of 2D bodies only (dimension 2)");
  parse_keywords(narg, arg);
  if (contours.empty())
    error->all(FLERR,
               "Compute pd/jintegral: needs at least one 'contour xlo xhi ylo yhi' around the "
               "crack tip");

  vector_flag = 1;
  size_vector = 3 * (int) contours.size();
  extvector = 0;
  vector = new double[size_vector];
  std::fill(vector, vector + size_vector, 0.0);
  comm_forward = 2;
  comm_reverse = NSUMS;
}

// the keywords after the compute's style: contour (repeatable), direction, spacing, radius,
// gradient
void ComputePDJIntegral::parse_keywords(int narg, char **arg)
{
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "contour")
      iarg += parse_contour(iarg, narg, arg);
    else if (key == "direction")
      iarg += parse_direction(iarg, narg, arg);
    else if (key == "spacing" || key == "radius") {
      const double v = keyword_number(iarg, 1, narg, arg, key.c_str());
      if (!(v > 0.0))
        error->all(FLERR, "Compute pd/jintegral: {} must be > 0, got {}", key, arg[iarg + 1]);
      if (key == "spacing") {
        spacing = v;
        spacing_set = true;
      } else {
        radius = v;
        radius_set = true;
      }
      iarg += 2;
    } else if (key == "gradient")
      iarg += parse_gradient(iarg, narg, arg);
    else
      error->all(FLERR,
                 "Compute pd/jintegral: unknown keyword '{}', expected contour, direction, "
                 "spacing, radius or gradient",
                 key);
  }
}

// value k after the keyword at arg[iarg], a finite number
double ComputePDJIntegral::keyword_number(int iarg, int k, int narg, char **arg, const char *key)
{
  if (iarg + k >= narg)
    error->all(FLERR, "Compute pd/jintegral: keyword '{}' needs {} value(s)", key, k);
  return pdfrac::finite_numeric(FLERR, arg[iarg + k], lmp, "Compute pd/jintegral", key);
}

int ComputePDJIntegral::parse_contour(int iarg, int narg, char **arg)
{
  pdfrac::Contour c{
      keyword_number(iarg, 1, narg, arg, "contour"), keyword_number(iarg, 2, narg, arg, "contour"),
      keyword_number(iarg, 3, narg, arg, "contour"), keyword_number(iarg, 4, narg, arg, "contour")};
  if (!(c.xhi > c.xlo && c.yhi > c.ylo))
    error->all(FLERR,
               "Compute pd/jintegral: contour {} {} {} {} must have xlo < xhi and "
               "ylo < yhi",
               arg[iarg + 1], arg[iarg + 2], arg[iarg + 3], arg[iarg + 4]);
  contours.push_back(c);
  return 5;
}

int ComputePDJIntegral::parse_direction(int iarg, int narg, char **arg)
{
  if (iarg + 1 >= narg)
    error->all(FLERR, "Compute pd/jintegral: keyword 'direction' needs x, -x, y or -y");
  const std::string d = arg[iarg + 1];
  if (d == "x")
    direction = {{1.0, 0.0}};
  else if (d == "-x")
    direction = {{-1.0, 0.0}};
  else if (d == "y")
    direction = {{0.0, 1.0}};
  else if (d == "-y")
    direction = {{0.0, -1.0}};
  else
    error->all(FLERR, "Compute pd/jintegral: direction must be x, -x, y or -y, got '{}'", d);
  return 2;
}

int ComputePDJIntegral::parse_gradient(int iarg, int narg, char **arg)
{
  if (iarg + 1 >= narg)
    error->all(FLERR, "Compute pd/jintegral: keyword 'gradient' needs auto, central or nonlocal");
  const std::string g = arg[iarg + 1];
  if (g == "auto")
    gradient = GRADIENT_AUTO;
  else if (g == "central")
    gradient = GRADIENT_CENTRAL;
  else if (g == "nonlocal")
    gradient = GRADIENT_NONLOCAL;
  else
    error->all(FLERR, "Compute pd/jintegral: gradient must be auto, central or nonlocal, got '{}'",
               g);
  return 2;
}

ComputePDJIntegral::~ComputePDJIntegral()
{
  delete[] vector;
  memory->destroy(sums);
  memory->destroy(grad);
  memory->destroy(near);
}

void ComputePDJIntegral::init()
{
  family = FixPDFamily::find(modify);
  model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  if (!family || !model)
    error->all(FLERR,
               "Compute pd/jintegral requires pair_style pd/bond (the bond forces of the domain "
               "term) defined before the run");
  // the nonlocal J of the bond-based model (Hu 2012, ch. 3): its domain term is a sum over
  // bond forces c w s e, which a state-based force is not
  if (!model->bond_based())
    error->all(FLERR,
               "Compute pd/jintegral: pair style {} is state-based; the peridynamic J-integral "
               "here is that of the bond-based model (pair_style pd/bond)",
               force->pair_style);
  if (domain->xperiodic || domain->yperiodic)
    error->all(FLERR,
               "Compute pd/jintegral: the body must have free boundaries in x and y (boundary "
               "s or f), not periodic ones");
  thickness = model->body_thickness();
  horizon = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) horizon = std::max(horizon, model->horizon(i, j));

  double vmax = 0.0, vall = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) vmax = std::max(vmax, atom->vfrac[i]);
  MPI_Allreduce(&vmax, &vall, 1, MPI_DOUBLE, MPI_MAX, world);
  if (!(vall > 0.0))
    error->all(FLERR, "Compute pd/jintegral: group {} has no nodes", group->names[igroup]);
  node_spacing = model->node_spacing(vall);
  // a graded node set (pd/graded's per-node horizons): each contour takes the spacing and
  // horizon of the level it lies in; otherwise those of the largest node volume and of the
  // type pairs, for every contour
  const double *h = model->node_horizons();
  graded = h != nullptr;
  resolution.clear();
  if (graded)
    graded_resolution(h, vall);
  else
    for (size_t k = 0; k < contours.size(); k++) {
      const double r = radius_set ? radius : 2.0 * node_spacing;
      resolution.push_back(
          {spacing_set ? spacing : node_spacing, r, model->max_bond_length() + r, horizon});
    }
  band = 0.0;
  for (const auto &r : resolution) band = std::max(band, r.band);
  setup_contours();
  check_contours_in_body();
}

void ComputePDJIntegral::setup_contours()
{
  points.clear();
  for (size_t k = 0; k < contours.size(); k++)
    points.push_back(pdfrac::contour_points(contours[k], direction, resolution[k].spacing));
}

/* ----------------------------------------------------------------------
   graded node sets: J is that of a body of one horizon where every node that enters it has
   a family of one horizon. A contour takes the horizon h and spacing dx of the nodes along
   it (within the largest spacing of the group); the nodes inside it and those within
   radius + 2 (h + dx) of it (the fit of W, the bonds across it, up to h + dx long, and the
   bonds of their gradients) must all have that horizon, else an ERROR names the contour:
   W and the bond forces of a family that spans two horizons are not those of the continuum
   of either, and a change of horizon inside R adds its own energy flux to J.
------------------------------------------------------------------------- */

void ComputePDJIntegral::graded_resolution(const double *h, double vall)
{
  double **x0 = atom->x0;
  const int *mask = atom->mask;
  const double *vfrac = atom->vfrac;
  const int nlocal = atom->nlocal;
  const double probe = model->node_spacing(vall);
  for (size_t k = 0; k < contours.size(); k++) {
    const auto &c = contours[k];
    // the nodes along the contour: -min h, max h, max volume, count
    double mine[4] = {-1e300, -1e300, 0.0, 0.0}, all[4];
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit) || distance_to_contour(c, x0[i][0], x0[i][1]) > probe) continue;
      mine[0] = std::max(mine[0], -h[i]);
      mine[1] = std::max(mine[1], h[i]);
      mine[2] = std::max(mine[2], vfrac[i]);
      mine[3] += 1.0;
    }
    MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_MAX, world);
    MPI_Allreduce(&mine[3], &all[3], 1, MPI_DOUBLE, MPI_SUM, world);
    if (!(all[3] > 0.0)) {
      // no node along it: outside the body, which check_contours_in_body() reports
      const double r = radius_set ? radius : 2.0 * node_spacing;
      resolution.push_back(
          {spacing_set ? spacing : node_spacing, r, model->max_bond_length() + r, horizon});
      continue;
    }
    const double hlo = -all[0], hhi = all[1];
    if (hhi > hlo * (1.0 + 1e-9))
      error->all(
          FLERR,
          "Compute pd/jintegral: contour {} ({:.6g} {:.6g} {:.6g} {:.6g}) crosses a change of "
          "resolution of the graded node set: the nodes along it have horizons from {:.6g} to "
          "{:.6g}; place each contour in a region of one horizon, at least its radius + 2 "
          "(horizon + spacing) of that region from any other",
          k + 1, c.xlo, c.xhi, c.ylo, c.yhi, hlo, hhi);
    const double dx = model->node_spacing(all[2]);
    const double r = radius_set ? radius : 2.0 * dx;
    const double bond = hhi + dx;    // the longest bond of the level under any volume rule
    const Resolution res{spacing_set ? spacing : dx, r, bond + r, hhi};
    const double reach = res.band + bond;

    // the nearest node of another horizon, inside the contour (distance 0) or near it
    double best[4] = {1e300, 0.0, 0.0, 0.0};    // distance, x, y, horizon
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit) || std::fabs(h[i] - hhi) <= 1e-9 * hhi) continue;
      const double d =
          c.contains(x0[i][0], x0[i][1]) ? 0.0 : distance_to_contour(c, x0[i][0], x0[i][1]);
      if (d <= reach && d < best[0])
        best[0] = d, best[1] = x0[i][0], best[2] = x0[i][1], best[3] = h[i];
    }
    struct {
      double d;
      int rank;
    } in{best[0], comm->me}, out{};
    MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
    if (out.d < 1e300) {
      MPI_Bcast(best, 4, MPI_DOUBLE, out.rank, world);
      if (best[0] == 0.0)
        error->all(
            FLERR,
            "Compute pd/jintegral: contour {} ({:.6g} {:.6g} {:.6g} {:.6g}) of horizon {:.6g} "
            "holds nodes of horizon {:.6g} (one at ({:.6g}, {:.6g})): a change of "
            "resolution inside a contour adds to J; the region inside it and {:.6g} around it "
            "must have one horizon",
            k + 1, c.xlo, c.xhi, c.ylo, c.yhi, hhi, best[3], best[1], best[2], reach);
      error->all(
          FLERR,
          "Compute pd/jintegral: contour {} ({:.6g} {:.6g} {:.6g} {:.6g}) of horizon {:.6g} is "
          "{:.6g} from a node of horizon {:.6g} at ({:.6g}, {:.6g}), closer than {:.6g} (radius "
          "{:.6g} + 2 x (horizon + spacing)): the fit of W and the bonds across the contour "
          "would reach a change of resolution of the graded node set; move the contour or "
          "widen the zone",
          k + 1, c.xlo, c.xhi, c.ylo, c.yhi, hhi, best[0], best[3], best[1], best[2], reach, r);
    }
    resolution.push_back(res);
  }
}

/* ----------------------------------------------------------------------
   the domain term needs the bonds on both sides of each contour line, and the contour
   term nodes around its points: a contour must lie in the body, at least one horizon
   from its outer boundary (seed Fig. 3.14). The body is the box of the reference nodes
   grown by half a spacing.
------------------------------------------------------------------------- */

void ComputePDJIntegral::check_contours_in_body()
{
  // graded sets: each node's own cell (half its spacing beyond it)
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  double **x0 = atom->x0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      const double e = graded ? 0.5 * model->node_spacing(atom->vfrac[i]) : 0.0;
      for (int d = 0; d < 2; d++) {
        lo[d] = std::min(lo[d], x0[i][d] - e);
        hi[d] = std::max(hi[d], x0[i][d] + e);
      }
    }
  double lo_all[2], hi_all[2];
  MPI_Allreduce(lo, lo_all, 2, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(hi, hi_all, 2, MPI_DOUBLE, MPI_MAX, world);
  const double edge = graded ? 0.0 : 0.5 * node_spacing;
  const double blo[2] = {lo_all[0] - edge, lo_all[1] - edge};
  const double bhi[2] = {hi_all[0] + edge, hi_all[1] + edge};
  const double tol = 1e-6 * node_spacing;
  for (size_t k = 0; k < contours.size(); k++) {
    const auto &c = contours[k];
    const double horizon = resolution[k].horizon;
    if (c.xlo < blo[0] || c.xhi > bhi[0] || c.ylo < blo[1] || c.yhi > bhi[1])
      error->all(FLERR,
                 "Compute pd/jintegral: contour {} ({} {} {} {}) is not inside the body "
                 "({} {} {} {})",
                 k + 1, c.xlo, c.xhi, c.ylo, c.yhi, blo[0], bhi[0], blo[1], bhi[1]);
    const double gap = std::min({c.xlo - blo[0], bhi[0] - c.xhi, c.ylo - blo[1], bhi[1] - c.yhi});
    if (gap < horizon - tol)
      error->all(FLERR,
                 "Compute pd/jintegral: contour {} ({} {} {} {}) is {} from the body's "
                 "boundary, closer than the horizon {}: its outer band of bonds would be cut",
                 k + 1, c.xlo, c.xhi, c.ylo, c.yhi, gap, horizon);
  }
}

void ComputePDJIntegral::grow()
{
  if (atom->nmax <= nmax) return;
  memory->destroy(sums);
  memory->destroy(grad);
  memory->destroy(near);
  nmax = atom->nmax;
  memory->create(sums, nmax, NSUMS, "pd/jintegral:sums");
  memory->create(grad, nmax, 2, "pd/jintegral:grad");
  memory->create(near, nmax, "pd/jintegral:near");
}

/* ----------------------------------------------------------------------
   per node, over the intact bonds on either end: the strain energy density W, the
   differences along x1 to the nearest nodes on the x1 line (central differences on
   grids), and the moments of the nonlocal gradient. Each bond adds the same value to
   both ends (the signs of xi and of u_j - u_i flip together).
------------------------------------------------------------------------- */

void ComputePDJIntegral::bond_sums()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  double **x = atom->x;
  double **x0 = atom->x0;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const double *vfrac = atom->vfrac;
  const double *e1 = direction.e1;
  const double aligned_max = 1.5 * node_spacing;

  for (int i = 0; i < nall; i++) {
    std::fill(sums[i], sums[i] + NSUMS, 0.0);
    near[i] = 0;
    if (!(mask[i] & groupbit)) continue;
    for (size_t k = 0; k < contours.size(); k++)
      if (distance_to_contour(contours[k], x0[i][0], x0[i][1]) <= resolution[k].band) near[i] = 1;
  }

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int b = 0; b < family->nbond[i]; b++) {
      const int j = (int) family->partner[i][b];
      if (!(mask[j] & groupbit) || !(near[i] || near[j])) continue;
      const double xi[2] = {x0[j][0] - x0[i][0], x0[j][1] - x0[i][1]};
      const double dxc[2] = {x[j][0] - x[i][0], x[j][1] - x[i][1]};
      const double du[2] = {dxc[0] - xi[0], dxc[1] - xi[1]};
      const double r = std::sqrt(dxc[0] * dxc[0] + dxc[1] * dxc[1]);
      const double r0 = family->r0(i, b);
      const double s = (r - r0) / r0;
      const double w = family->weight(i, b);
      const double c = pdfrac::bond_coefficient(*model, *family, type, i, j, b);
      double v[NSUMS] = {0.25 * c * s * s * r0};
      const double xi1 = xi[0] * e1[0] + xi[1] * e1[1];
      const double xi2 = xi[1] * e1[0] - xi[0] * e1[1];
      // the nearest nodes on the x1 line: within 1.5 spacings (on a graded set, of each end's
      // own spacing, so a node next to a coarser or finer one has no central difference)
      bool aligned_i = false, aligned_j = false;
      if (std::fabs(xi2) <= 1e-6 * r0) {
        aligned_i = r0 <= (graded ? 1.5 * model->node_spacing(vfrac[i]) : aligned_max);
        aligned_j = r0 <= (graded ? 1.5 * model->node_spacing(vfrac[j]) : aligned_max);
      }
      if (aligned_i || aligned_j) {
        // per unit volume of the other node, which sum() multiplies back in below
        v[SUM_D1] = du[0] / xi1;
        v[SUM_D2] = du[1] / xi1;
        v[SUM_ND] = 1.0;
      }
      v[SUM_K11] = w * xi[0] * xi[0];
      v[SUM_K12] = w * xi[0] * xi[1];
      v[SUM_K22] = w * xi[1] * xi[1];
      v[SUM_B11] = w * du[0] * xi[0];
      v[SUM_B12] = w * du[0] * xi[1];
      v[SUM_B21] = w * du[1] * xi[0];
      v[SUM_B22] = w * du[1] * xi[1];
      for (int k = 0; k < NSUMS; k++) {
        // the difference sums count neighbours; the others are volume integrals
        const bool counted = (k == SUM_D1 || k == SUM_D2 || k == SUM_ND);
        if (!counted) {
          sums[i][k] += v[k] * vfrac[j];
          sums[j][k] += v[k] * vfrac[i];
        } else {
          if (aligned_i) sums[i][k] += v[k];
          if (aligned_j) sums[j][k] += v[k];
        }
      }
    }
  }
  comm_mode = COMM_SUMS;
  pdfrac::compat::reverse_comm(comm, this);
}

/* ----------------------------------------------------------------------
   du/dx1 of the nodes near a contour: central differences where both neighbours on
   the x1 line are bonded (auto, central), one-sided where one is (central), else the
   nonlocal gradient of the intact bonds; then sent to the ghost copies
------------------------------------------------------------------------- */

void ComputePDJIntegral::gradients()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) grad[i][0] = grad[i][1] = 0.0;
  bigint none = 0;    // bonded nodes without any gradient
  for (int i = 0; i < nlocal; i++) {
    if (!near[i]) continue;
    const double *q = sums[i];
    const double nd = q[SUM_ND];
    const bool central = nd > 1.5 || (gradient == GRADIENT_CENTRAL && nd > 0.5);
    if (central && gradient != GRADIENT_NONLOCAL) {
      grad[i][0] = q[SUM_D1] / nd;
      grad[i][1] = q[SUM_D2] / nd;
    } else if (!pdfrac::nonlocal_gradient(q + SUM_K11, q + SUM_B11, direction.e1, grad[i])) {
      // the intact bonds lie on one line: differences along x1 if there are any
      if (nd > 0.5) {
        grad[i][0] = q[SUM_D1] / nd;
        grad[i][1] = q[SUM_D2] / nd;
      } else if (q[SUM_K11] + q[SUM_K22] > 0.0) {
        grad[i][0] = grad[i][1] = 0.0;
        none++;
      }
    }
  }
  bigint none_all = 0;
  MPI_Allreduce(&none, &none_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (none_all > 0 && !warned_no_gradient) {
    if (comm->me == 0)
      error->warning(FLERR,
                     "Compute pd/jintegral {}: {} bonded nodes near the contours have no "
                     "gradient (intact bonds on one line, none along x1); du/dx1 = 0 is used "
                     "for them (reported once)",
                     id, none_all);
    warned_no_gradient = true;
  }
  comm_mode = COMM_GRAD;
  pdfrac::compat::forward_comm(comm, this);
}

/* ----------------------------------------------------------------------
   sum over the contour points of weight x n1 x W, W fitted from the nodes near each
   point; every rank adds the moments of its own nodes, the fits are solved after the sum
------------------------------------------------------------------------- */

double ComputePDJIntegral::contour_term(int k)
{
  const auto &pts = points[k];
  const double radius = resolution[k].radius;
  std::vector<double> moments(pts.size() * pdfrac::LinearFit::kMoments, 0.0);
  double **x0 = atom->x0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!near[i]) continue;
    for (size_t p = 0; p < pts.size(); p++) {
      const double dx = x0[i][0] - pts[p].x, dy = x0[i][1] - pts[p].y;
      if (dx * dx + dy * dy >= radius * radius) continue;
      pdfrac::LinearFit fit;
      fit.add(dx, dy, sums[i][SUM_W], radius);
      double *m = &moments[p * pdfrac::LinearFit::kMoments];
      for (int q = 0; q < pdfrac::LinearFit::kMoments; q++) m[q] += fit.m[q];
    }
  }
  std::vector<double> all(moments.size());
  MPI_Allreduce(moments.data(), all.data(), (int) all.size(), MPI_DOUBLE, MPI_SUM, world);
  double term = 0.0;
  for (size_t p = 0; p < pts.size(); p++) {
    pdfrac::LinearFit fit;
    std::copy(&all[p * pdfrac::LinearFit::kMoments], &all[(p + 1) * pdfrac::LinearFit::kMoments],
              fit.m);
    if (fit.empty())
      error->all(FLERR,
                 "Compute pd/jintegral: no node within {} of the point ({}, {}) of contour {}: "
                 "the contour leaves the body",
                 radius, pts[p].x, pts[p].y, k + 1);
    term += pts[p].weight_n1 * fit.value();
  }
  return term;
}

/* ----------------------------------------------------------------------
   over the intact bonds with one end inside the contour and one outside: the force
   density on the inside end from the outside end, dotted with the sum of the gradients
------------------------------------------------------------------------- */

double ComputePDJIntegral::domain_term(int k)
{
  const auto &c = contours[k];
  double **x = atom->x;
  double **x0 = atom->x0;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const double *vfrac = atom->vfrac;
  double term = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!near[i]) continue;
    const bool inside_i = c.contains(x0[i][0], x0[i][1]);
    for (int b = 0; b < family->nbond[i]; b++) {
      const int j = (int) family->partner[i][b];
      if (!(mask[j] & groupbit) || c.contains(x0[j][0], x0[j][1]) == inside_i) continue;
      const double d[2] = {x[j][0] - x[i][0], x[j][1] - x[i][1]};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1]);
      const double r0 = family->r0(i, b);
      const double fs =
          pdfrac::bond_coefficient(*model, *family, type, i, j, b) * (r - r0) / (r0 * r);
      // force density on i from j
      const double fi[2] = {fs * d[0], fs * d[1]};
      if (inside_i)
        term += pdfrac::bond_domain_term(fi, grad[i], grad[j], vfrac[i], vfrac[j]);
      else {
        const double fj[2] = {-fi[0], -fi[1]};
        term += pdfrac::bond_domain_term(fj, grad[j], grad[i], vfrac[j], vfrac[i]);
      }
    }
  }
  double all = 0.0;
  MPI_Allreduce(&term, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all / thickness;
}

void ComputePDJIntegral::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (!family->built())
    error->all(FLERR, "Compute pd/jintegral: the bonds are built at the first run or minimize; "
                      "evaluate it after one (run 0 is enough)");
  family->ensure_local();
  grow();
  bond_sums();
  gradients();
  for (size_t k = 0; k < contours.size(); k++) {
    const double ct = contour_term((int) k);
    const double dt = domain_term((int) k);
    vector[3 * k] = ct + dt;
    vector[3 * k + 1] = ct;
    vector[3 * k + 2] = dt;
  }
}

int ComputePDJIntegral::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    buf[m++] = grad[list[k]][0];
    buf[m++] = grad[list[k]][1];
  }
  return m;
}

void ComputePDJIntegral::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    grad[i][0] = buf[m++];
    grad[i][1] = buf[m++];
  }
}

int ComputePDJIntegral::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < NSUMS; k++) buf[m++] = sums[i][k];
  return m;
}

void ComputePDJIntegral::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int q = 0; q < NSUMS; q++) sums[list[k]][q] += buf[m++];
}

double ComputePDJIntegral::memory_usage()
{
  return (double) nmax * ((NSUMS + 2) * sizeof(double) + sizeof(char));
}
