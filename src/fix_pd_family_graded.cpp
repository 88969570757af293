/* ----------------------------------------------------------------------
   PDFRAC: bond families (internal fix PD_FAMILY) of graded node sets: the patch-test
   correction of the bonds near a change of resolution (core/horizon_rule.h), run on the
   bonds of this rank with the ghosts' shares communicated, at every build.
------------------------------------------------------------------------- */

#include "fix_pd_family.h"

#include "atom.h"
#include "comm.h"
#include "core/horizon_rule.h"
#include "domain.h"
#include "error.h"
#include "neighbor.h"
#include "pd_bond_model.h"

#include <cfloat>
#include <array>
#include <cmath>
#include <utility>

using namespace LAMMPS_NS;
using pdfrac::PDBondModel;

namespace {
// a node is held (its third moment is zeroed) when the body reaches beyond its horizon in
// every direction: a probe point at kProbeReach horizons along each of the 8 (2D) or 26
// (3D) directions to the neighbouring cells of a grid lies in the cell of a node. A node
// a free surface cuts keeps the moment of its cut family, which no factor of the bonds
// near a change of resolution should try to cancel.
constexpr double kProbeReach = 1.05;
// the correction's tolerance: the largest third moment left, relative to the largest before
constexpr double kPatchTolerance = 1.0e-10;
constexpr int kPatchIterations = 5000;
// moments left above this share of those before are a WARNING
constexpr double kPatchLeft = 1.0e-6;
// the bonds whose factors the correction may change: those within this many bonds of a
// node whose family spans two horizons (the others keep 1 and their moments)
constexpr int kPatchHops = 2;

// the family fix's ghost communication and MPI reductions, for the solver
struct FamilyPatchComm : pdfrac::PatchComm {
  FixPDFamily *fix;
  MPI_Comm world;
  FamilyPatchComm(FixPDFamily *f, MPI_Comm w) : fix(f), world(w) {}
  void sum_to_owners(double *v, int width) override { fix->reverse_sum_array(v, width); }
  void copy_to_copies(double *v, int width) override { fix->forward_array(v, width); }
  double sum_all(double x) override
  {
    double all = 0.0;
    MPI_Allreduce(&x, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  double max_all(double x) override
  {
    double all = 0.0;
    MPI_Allreduce(&x, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    return all;
  }
};
}    // namespace

/* ----------------------------------------------------------------------
   held nodes (local, of those flagged in `which`): the probes of kProbeReach. A node's
   candidates hold every node within kProbeReach h_i + dx_j (PairPD::graded_reach), so
   every cell a probe point can lie in. The family volume cannot tell a free surface at
   this accuracy: on 3D grids the HHB shares overfill the ball by 1-2 %, as much as a
   surface at 0.9 horizons takes away.
------------------------------------------------------------------------- */

std::vector<char> FixPDFamily::held_nodes(PDBondModel *model, const std::vector<char> &which)
{
  const int nlocal = atom->nlocal;
  const double *h = model->node_horizons();
  const double *vfrac = atom->vfrac;
  double **x = atom->x;
  const int dim = domain->dimension;
  // the probe directions: the offsets to the 8 or 26 neighbouring cells, unit length
  std::vector<std::array<double, 3>> probes;
  for (int a = -1; a <= 1; a++)
    for (int b = -1; b <= 1; b++)
      for (int c = (dim == 3 ? -1 : 0); c <= (dim == 3 ? 1 : 0); c++) {
        if (a == 0 && b == 0 && c == 0) continue;
        const double n = sqrt((double) (a * a + b * b + c * c));
        probes.push_back({a / n, b / n, c / n});
      }
  std::vector<char> held(nlocal, 0);
  for (int ii = 0; ii < candidates.inum; ii++) {
    const int i = candidates.ilist[ii];
    if (i >= nlocal || !which[i]) continue;
    const int *jlist = candidates.firstneigh[i];
    const int n = candidates.numneigh[i];
    bool inside = true;
    for (size_t k = 0; k < probes.size() && inside; k++) {
      double p[3];
      for (int d = 0; d < 3; d++) p[d] = x[i][d] + kProbeReach * h[i] * probes[k][d];
      inside = false;
      for (int jj = 0; jj < n && !inside; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        const double half = 0.5 * model->node_spacing(vfrac[j]) * (1.0 + 1.0e-9);
        bool in_cell = true;
        for (int d = 0; d < dim; d++) in_cell = in_cell && fabs(x[j][d] - p[d]) <= half;
        inside = in_cell;
      }
    }
    held[i] = inside ? 1 : 0;
  }
  return held;
}

/* ----------------------------------------------------------------------
   the correction (the model asks for it, on graded sets): bonds with an end within one
   bond of a node whose family spans two horizons take part; the nodes they reach are
   constrained (when held), the rest of the set keeps beta = 1 and its zero third moments
------------------------------------------------------------------------- */

void FixPDFamily::correct_patch_test(PDBondModel *model)
{
  patch_summary.clear();
  const double *h = model->node_horizons();
  if (!h || !model->corrects_patch_test()) return;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const std::vector<double> near = patch_band(h);
  PatchBonds listed;
  list_patch_bonds(model, near, listed);
  // only nodes a listed bond reaches can be held: the others keep their moments whatever
  // the factors
  std::vector<double> reached(nall, 0.0);
  for (const pdfrac::PatchBond &bond : listed.bonds) reached[bond.i] = reached[bond.j] = 1.0;
  reverse_sum_array(reached.data());
  std::vector<char> reachable(nlocal, 0);
  for (int i = 0; i < nlocal; i++) reachable[i] = reached[i] > 0.0 ? 1 : 0;
  // and only nodes of one material: a family across two materials has a third moment of
  // its own (the contrast of their micromoduli), which is the interface's physics
  std::vector<double> mixed(nall, 0.0);
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      const int j = (int) partner[i][b];
      const double cij = model->bond_stiffness(type[i], type[j], kind(i, b));
      const double cii = model->bond_stiffness(type[i], type[i], kind(i, b));
      const double cjj = model->bond_stiffness(type[j], type[j], kind(i, b));
      if (fabs(cij - cii) > 1.0e-9 * cii || fabs(cij - cjj) > 1.0e-9 * cjj)
        mixed[i] = mixed[j] = 1.0;
    }
  reverse_sum_array(mixed.data());
  for (int i = 0; i < nlocal; i++)
    if (mixed[i] > 0.0) reachable[i] = 0;
  const std::vector<char> held = held_nodes(model, reachable);
  FamilyPatchComm pcomm(this, world);
  const pdfrac::PatchCorrection result =
      pdfrac::patch_correction(domain->dimension, nlocal, nall, listed.bonds, held, kPatchTolerance,
                               kPatchIterations, pcomm, std::move(listed.fixed));
  for (size_t k = 0; k < listed.bonds.size(); k++) {
    const int i = listed.where[k].first, b = listed.where[k].second;
    set_build_weight(i, b, weight(i, b) * result.beta[k]);
  }
  report_patch_correction(result, listed.bonds.size(), held);
}

// the nodes next to a change of resolution, then kPatchHops - 1 bonds further (1: in the
// band; local and ghost nodes)
std::vector<double> FixPDFamily::patch_band(const double *h)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  std::vector<double> near(nall, 0.0);
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      const int j = (int) partner[i][b];
      if (h[i] != h[j]) near[i] = near[j] = 1.0;
    }
  for (int pass = 0; pass < kPatchHops; pass++) {
    reverse_sum_array(near.data());
    for (int i = 0; i < nall; i++) near[i] = (i < nlocal && near[i] > 0.0) ? 1.0 : 0.0;
    forward_array(near.data(), 1);
    if (pass == kPatchHops - 1) break;
    std::vector<double> grown(near);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++) {
        const int j = (int) partner[i][b];
        if (near[i] > 0.0 || near[j] > 0.0) grown[i] = grown[j] = 1.0;
      }
    near.swap(grown);
  }
  return near;
}

// the bonds with an end in the band (the correction may scale them), and the third moments
// the others give their nodes
void FixPDFamily::list_patch_bonds(PDBondModel *model, const std::vector<double> &near,
                                   PatchBonds &out)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int *type = atom->type;
  const double *vfrac = atom->vfrac;
  double **x = atom->x;
  const int dim = domain->dimension, nc = dim == 2 ? 4 : 10;
  out.fixed.assign(nc * (size_t) nall, 0.0);
  double q[10];
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      const int j = (int) partner[i][b];
      const double d[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1],
                           dim == 2 ? 0.0 : x[j][2] - x[i][2]};
      const double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double c = model->bond_stiffness(type[i], type[j], kind(i, b)) * weight(i, b);
      const pdfrac::PatchBond bond{
          i, j, {d[0] / r, d[1] / r, d[2] / r}, c * vfrac[j], c * vfrac[i]};
      if (near[i] > 0.0 || near[j] > 0.0) {
        out.bonds.push_back(bond);
        out.where.emplace_back(i, b);
        continue;
      }
      pdfrac::third_moment_terms(dim, bond.e, q);
      for (int k = 0; k < nc; k++) {
        out.fixed[nc * (size_t) i + k] += bond.k_i * q[k];
        out.fixed[nc * (size_t) j + k] -= bond.k_j * q[k];
      }
    }
}

// the log line and patch_summary; factors that are not finite or not positive are ERRORs,
// moments left above kPatchLeft a WARNING
void FixPDFamily::report_patch_correction(const pdfrac::PatchCorrection &result, size_t nlisted,
                                          const std::vector<char> &held)
{
  double lo = 1.0, hi = 1.0, changed = 0.0, nheld = 0.0;
  for (double beta : result.beta) {
    lo = MIN(lo, beta);
    hi = MAX(hi, beta);
    if (beta != 1.0) changed += 1.0;
  }
  for (char c : held)
    if (c) nheld += 1.0;
  double mine[2] = {-lo, hi}, all[2];
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MAX, world);
  double counts[3] = {changed, nheld, (double) nlisted}, counts_all[3];
  MPI_Allreduce(counts, counts_all, 3, MPI_DOUBLE, MPI_SUM, world);
  patch_summary = {-all[0],       all[1],       result.residual, (double) result.iterations,
                   counts_all[0], counts_all[1]};
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "PD_FAMILY: patch-test correction across resolutions: {:.0f} of {:.0f} bonds "
                   "near a change of resolution scaled by {:.4g} to {:.4g}, third moments of "
                   "{:.0f} held nodes there to {:.2e} of before ({} iterations)\n",
                   counts_all[0], counts_all[2], -all[0], all[1], counts_all[1], result.residual,
                   result.iterations);
  if (!(all[0] > -1.0e300) || !std::isfinite(result.residual))
    error->all(FLERR, "Fix PD_FAMILY: the patch-test correction of the graded bonds failed "
                      "(non-finite factors); use pair_style ... patch no and report the input");
  if (-all[0] <= 0.0)
    error->all(FLERR,
               "Fix PD_FAMILY: the patch-test correction needs a bond factor {:.4g} <= 0 "
               "across a change of resolution; grade the node set more gently (a factor 2 "
               "per level, zones wider than two coarse horizons) or use pair_style ... "
               "patch no",
               -all[0]);
  if (result.residual > kPatchLeft && comm->me == 0)
    error->warning(FLERR,
                   "Fix PD_FAMILY: the patch-test correction left {:.2e} of the third moments "
                   "near the changes of resolution ({} iterations): ghost forces of about that "
                   "share of the uncorrected ones remain there",
                   result.residual, result.iterations);
}
