/* ----------------------------------------------------------------------
   PDFRAC: the lamina part of the family build. Lamina types with "scaling moments" get
   fiber and matrix bond weights fitted to the rotated orthotropic Qbar (core/lamina_fit.h);
   every lamina class, fitted or not, is then measured on its bulk nodes and reported.
   The per-node sums are over bond ends: a bond stored on node i is seen from i and from
   its partner j (a ghost when it belongs to another rank or is a periodic image), and the
   ghosts' shares go back to their owners by reverse communication.
------------------------------------------------------------------------- */

#include "fix_pd_family.h"

#include "atom.h"
#include "comm.h"
#include "error.h"

#include "core/lamina_fit.h"
#include "pd_bond_model.h"

#include <cfloat>
#include <cmath>
#include <vector>

using namespace LAMMPS_NS;
using pdfrac::PDBondModel;

namespace {

// a family is a bulk family when its matrix stiffness sum is near the largest of its class
// and the stiffness-weighted mean bond direction is near zero (a node near a surface misses
// one side); perturbed node sets spread the sums by a few percent
constexpr double kBulkSumShare = 0.85;
constexpr double kBulkDipole = 0.06;
constexpr double kNoOffset = 1.0e300;    // no candidate on that side
constexpr int kMaxNewtonSteps = 60;
// report_lamina's sums per class: volume, nodes, moments (5), fiber bonds, energies (fiber
// across, along; matrix across, along)
constexpr int kReportSums = 12;

}    // namespace

// every bond of the kind (-1: all) seen from both ends: visit(end, i, b), end.node the node
// it is seen from, (i, b) where it is stored
template <class Visit> void FixPDFamily::for_each_bond_end(int kind_only, Visit visit)
{
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      if (kind_only >= 0 && kind(i, b) != kind_only) continue;
      const int j = (int) partner[i][b];
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      visit(BondEnd{i, j, dx, dy}, i, b);
      visit(BondEnd{j, i, -dx, -dy}, i, b);
    }
}

// every node's lamina target (local and ghost; flag: a lamina node, and with fitted_only
// one fitted to Qbar); false when no rank has such a node
bool FixPDFamily::lamina_targets(PDBondModel *model, bool fitted_only,
                                 std::vector<pdfrac::LaminaTarget> &target, std::vector<char> &flag)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  target.assign(nall, pdfrac::LaminaTarget());
  flag.assign(nall, 0);
  int any = 0, any_all = 0;
  for (int i = 0; i < nall; i++) {
    flag[i] = scaling->lamina_target(i, target[i]) && (!fitted_only || target[i].fit_moments);
    if (i < nlocal && flag[i]) any = 1;
  }
  MPI_Allreduce(&any, &any_all, 1, MPI_INT, MPI_MAX, world);
  return any_all != 0;
}

/* ----------------------------------------------------------------------
   the bulk nodes of every lamina class, before any scaling: nodes whose family is as full
   as their class allows. A full family: on a grid (a tenth or more of the class share the
   largest sum of w r V) the fullest families; on an irregular node set a sum within
   kBulkSumShare of the largest and a weighted mean direction near zero (a node near a
   surface misses one side). Best: the whole family is of the node's class; else: its fiber
   line is (no ply border or other type cuts it); else: the fullest families of the class.
------------------------------------------------------------------------- */

void FixPDFamily::find_lamina_bulk(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double *vfrac = atom->vfrac;
  lamina_bulk.assign(nall, 0.0);
  std::vector<pdfrac::LaminaTarget> target;
  std::vector<char> lamina;
  if (!lamina_targets(model, false, target, lamina)) {
    lamina_bulk.clear();
    return;
  }
  const int nclass = scaling->scale_classes();
  auto cls = [&](int i) { return scaling->scale_class(i); };
  // geometry only (w r V): a node next to another type has a full family too
  std::vector<double> ssum(nall, 0.0), dipx(nall, 0.0), dipy(nall, 0.0);
  std::vector<double> cut_fiber(nall, 0.0), cut_any(nall, 0.0);
  for_each_bond_end(PDBondModel::BOND_MATRIX, [&](const BondEnd &e, int i, int b) {
    if (!lamina[e.node]) return;
    const double r = r0(i, b);
    const double k = weight(i, b) * r * vfrac[e.other];
    ssum[e.node] += k;
    dipx[e.node] += k * e.dx / r;
    dipy[e.node] += k * e.dy / r;
    if (lamina[e.other] && cls(e.other) == cls(e.node)) return;
    cut_any[e.node] += 1.0;
    const auto &t = target[e.node];
    if (std::fabs(pdfrac::fiber_deviation(e.dx, e.dy, t.cos_phi, t.sin_phi)) <=
        pdfrac::kFiberCandidateWindow)
      cut_fiber[e.node] += 1.0;
  });
  for (auto *v : {&ssum, &dipx, &dipy, &cut_fiber, &cut_any}) reverse_sum_array(v->data());
  std::vector<double> smax(nclass, 0.0), smax_all(nclass, 0.0);
  for (int i = 0; i < nlocal; i++)
    if (lamina[i]) smax[cls(i)] = MAX(smax[cls(i)], ssum[i]);
  MPI_Allreduce(smax.data(), smax_all.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  std::vector<double> count(2 * nclass, 0.0), count_all(2 * nclass, 0.0);
  for (int i = 0; i < nlocal; i++)
    if (lamina[i]) {
      count[2 * cls(i)] += 1.0;
      if (ssum[i] >= (1.0 - 1.0e-9) * smax_all[cls(i)]) count[2 * cls(i) + 1] += 1.0;
    }
  MPI_Allreduce(count.data(), count_all.data(), 2 * nclass, MPI_DOUBLE, MPI_SUM, world);
  // each node's level: 3 a full family all in its class, 2 a full family whose fiber line
  // no other class cuts, 1 the fullest of its class; a class takes its highest level found
  // (plies narrower than two horizons have no level 3 node)
  std::vector<int> level(nlocal, 0);
  std::vector<double> best(nclass, 0.0), best_all(nclass, 0.0);
  for (int i = 0; i < nlocal; i++) {
    if (!lamina[i]) continue;
    const int c = cls(i);
    const bool grid = count_all[2 * c + 1] >= 0.1 * count_all[2 * c];
    const bool fullest = ssum[i] >= (1.0 - 1.0e-9) * smax_all[c];
    const bool full = grid ? fullest
                           : ssum[i] >= kBulkSumShare * smax_all[c] &&
                                 std::hypot(dipx[i], dipy[i]) <= kBulkDipole * ssum[i];
    level[i] = full && cut_any[i] == 0.0 ? 3 : full && cut_fiber[i] == 0.0 ? 2 : fullest ? 1 : 0;
    best[c] = MAX(best[c], (double) level[i]);
  }
  MPI_Allreduce(best.data(), best_all.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  for (int i = 0; i < nlocal; i++)
    if (lamina[i] && level[i] > 0 && level[i] >= (int) best_all[cls(i)]) lamina_bulk[i] = 1.0;
  forward_array(lamina_bulk.data(), 1);
}

/* ----------------------------------------------------------------------
   the fit, in the order of its dependencies: bulk nodes, fiber bands, fiber tilts,
   fiber weights and their class factor, then the matrix factors by Newton's method
------------------------------------------------------------------------- */

void FixPDFamily::fit_lamina_moments(PDBondModel *model)
{
  const int nall = atom->nlocal + atom->nghost;
  LaminaFit f;
  f.model = model;
  f.scaling = scaling;
  if (!lamina_targets(model, true, f.target, f.fitted)) return;
  f.nclass = scaling->scale_classes();

  // bulk nodes: found before any scaling (find_lamina_bulk), of the fitted classes only (a
  // type with the seed's scaling keeps its own factors)
  if ((int) lamina_bulk.size() < nall)
    error->all(FLERR, "Fix PD_FAMILY: lamina bulk nodes not found before the fit");
  f.bulk.assign(nall, 0.0);
  for (int i = 0; i < nall; i++) f.bulk[i] = f.fitted[i] ? lamina_bulk[i] : 0.0;

  fit_fiber_bands(f);
  fit_fiber_weights(f);
  fit_class_targets(f);
  fit_fiber_factor(f);
  fit_matrix_factors(f);
  set_matrix_weights(f);
  if (model->surface_correction()) raise_surface_families(f);

  // the fiber candidates outside both ends' bands are no bonds
  drop_build_bonds(f.unused_fiber);
  record_lamina_fit(f);
}

int FixPDFamily::LaminaFit::cls(int i) const
{
  return scaling->scale_class(i);
}

double FixPDFamily::LaminaFit::deviation(const BondEnd &e) const
{
  const auto &t = target[e.node];
  return pdfrac::fiber_deviation(e.dx, e.dy, t.cos_phi, t.sin_phi);
}

// the partner's distance from the fiber line through the node
double FixPDFamily::LaminaFit::offset(const BondEnd &e) const
{
  const auto &t = target[e.node];
  return std::fabs(-e.dx * t.sin_phi + e.dy * t.cos_phi);
}

double FixPDFamily::LaminaFit::fiber_end(const BondEnd &e) const
{
  return fitted[e.node]
             ? pdfrac::fiber_end_factor(deviation(e), offset(e), band[e.node], mu[e.node])
             : 1.0;
}

// the matrix factor of a bond seen from node (1 for nodes not fitted)
double FixPDFamily::LaminaFit::matrix_end(int node, double n1, double n2) const
{
  if (!fitted[node]) return 1.0;
  double mm[5];
  pdfrac::direction_moments(n1, n2, mm);
  return pdfrac::matrix_factor(&a[5 * cls(node)], mm);
}

double FixPDFamily::fit_stiffness(const LaminaFit &f, const BondEnd &e, int i, int b,
                                  int kind) const
{
  const int *type = atom->type;
  return f.model->bond_stiffness(type[e.node], type[e.other], kind) * weight(i, b) * r0(i, b);
}

// each fitted node's fiber band and the tilt of its band weights
void FixPDFamily::fit_fiber_bands(LaminaFit &f)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double *vfrac = atom->vfrac;
  const std::vector<char> &fitted = f.fitted;

  // fiber bands: the smallest distance from the fiber line on each side, or one on it
  std::vector<double> above(nall, kNoOffset), below(nall, kNoOffset), off(nall, 1.0);
  if (fibers)
    for_each_bond_end(PDBondModel::BOND_FIBER, [&](const BondEnd &e, int, int) {
      if (!fitted[e.node]) return;
      const double d = f.deviation(e), p = f.offset(e);
      if (pdfrac::on_fiber_line(d))
        off[e.node] = 0.0;
      else if (d > 0.0)
        above[e.node] = MIN(above[e.node], p);
      else
        below[e.node] = MIN(below[e.node], p);
    });
  reverse_min_array(above.data());
  reverse_min_array(below.data());
  reverse_min_array(off.data());
  std::vector<double> &band = f.band;
  band.assign(nall, -1.0);
  for (int i = 0; i < nlocal; i++)
    if (fitted[i])
      band[i] = pdfrac::fiber_band(above[i] < kNoOffset ? above[i] : -1.0,
                                   below[i] < kNoOffset ? below[i] : -1.0, off[i] == 0.0);
  forward_array(band.data(), 1);

  // the tilt of each node's band weights that cancels its odd moment n1^3 n2
  std::vector<double> s0(nall, 0.0), s1(nall, 0.0);
  if (fibers)
    for_each_bond_end(PDBondModel::BOND_FIBER, [&](const BondEnd &e, int i, int b) {
      if (!fitted[e.node]) return;
      const double d = f.deviation(e);
      if (pdfrac::fiber_end_factor(d, f.offset(e), band[e.node], 0.0) == 0.0) return;
      const double odd = std::pow(std::cos(d), 3) * std::sin(d);
      const double k = fit_stiffness(f, e, i, b, PDBondModel::BOND_FIBER) * vfrac[e.other];
      s0[e.node] += k * odd;
      s1[e.node] += k * odd * std::tan(d);
    });
  reverse_sum_array(s0.data());
  reverse_sum_array(s1.data());
  // only a band with bonds on both sides of the line is tilted: on the line, or on one side
  // only (a node at a ply border), every deviation has one sign (at round-off on the line)
  // and the tilt would take all the weight away
  f.mu.assign(nall, 0.0);
  for (int i = 0; i < nlocal; i++) {
    const bool two_sided = off[i] != 0.0 && above[i] < kNoOffset && below[i] < kNoOffset;
    f.mu[i] = two_sided ? pdfrac::fiber_tilt(s0[i], s1[i]) : 0.0;
  }
  forward_array(f.mu.data(), 1);
}

// fiber weights: the mean of the two ends' band factors; per class the bulk volume and
// the bulk nodes' sum k r V n1^4 along the fibers
void FixPDFamily::fit_fiber_weights(LaminaFit &f)
{
  const int nlocal = atom->nlocal;
  const int nclass = f.nclass;
  const double *vfrac = atom->vfrac;
  double **x = atom->x;
  const std::vector<double> &bulk = f.bulk;

  std::vector<double> along(nclass, 0.0);
  std::vector<double> bulk_volume(nclass, 0.0);
  f.along.assign(nclass, 0.0);
  f.bulk_volume.assign(nclass, 0.0);
  for (int i = 0; i < nlocal; i++)
    if (bulk[i] > 0.0) bulk_volume[f.cls(i)] += vfrac[i];
  MPI_Allreduce(bulk_volume.data(), f.bulk_volume.data(), nclass, MPI_DOUBLE, MPI_SUM, world);
  if (fibers) {
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++) {
        if (kind(i, b) != PDBondModel::BOND_FIBER) continue;
        const int j = (int) partner[i][b];
        const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
        const BondEnd ei{i, j, dx, dy}, ej{j, i, -dx, -dy};
        set_build_weight(i, b, weight(i, b) * 0.5 * (f.fiber_end(ei) + f.fiber_end(ej)));
      }
    for_each_bond_end(PDBondModel::BOND_FIBER, [&](const BondEnd &e, int i, int b) {
      if (bulk[e.node] <= 0.0) return;
      const double c = std::cos(f.deviation(e));
      along[f.cls(e.node)] += vfrac[e.node] * vfrac[e.other] *
                              fit_stiffness(f, e, i, b, PDBondModel::BOND_FIBER) * c * c * c * c;
    });
  }
  MPI_Allreduce(along.data(), f.along.data(), nclass, MPI_DOUBLE, MPI_SUM, world);
}

// per class: the fiber stiffness and Qbar of its fitted nodes (the same on each of them)
void FixPDFamily::fit_class_targets(LaminaFit &f)
{
  const int nlocal = atom->nlocal;
  const int nclass = f.nclass;
  const std::vector<char> &fitted = f.fitted;
  const std::vector<pdfrac::LaminaTarget> &target = f.target;

  std::vector<double> q_fiber(nclass, 0.0);
  // every node of a class has the class's values: the largest over ranks is theirs (ranks
  // without nodes of the class give the lowest double; Qbar16, Qbar26 may be negative)
  std::vector<double> qbar(5 * nclass, -DBL_MAX);
  f.q_fiber.assign(nclass, 0.0);
  f.qbar.assign(5 * nclass, 0.0);
  for (int i = 0; i < nlocal; i++)
    if (fitted[i]) {
      q_fiber[f.cls(i)] = target[i].q_fiber;
      for (int k = 0; k < 5; k++) qbar[5 * f.cls(i) + k] = target[i].qbar[k];
    }
  MPI_Allreduce(q_fiber.data(), f.q_fiber.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(qbar.data(), f.qbar.data(), 5 * nclass, MPI_DOUBLE, MPI_MAX, world);
}

// the class factor of the fiber weights, that gives the bulk nodes sum k r V n1^4 =
// 2 (Q11 - Q22) along the fibers; then the fiber bonds' moments on the bulk nodes, and what
// the matrix must add to them
void FixPDFamily::fit_fiber_factor(LaminaFit &f)
{
  const int nlocal = atom->nlocal;
  const int nclass = f.nclass;
  const double *vfrac = atom->vfrac;
  const std::vector<double> &bulk = f.bulk;
  const std::vector<double> &bulk_volume_all = f.bulk_volume;

  std::vector<double> alpha(nclass, 0.0);
  for (int c = 0; c < nclass; c++)
    alpha[c] = f.along[c] > 0.0 ? 2.0 * f.q_fiber[c] * bulk_volume_all[c] / f.along[c] : 0.0;
  if (fibers)
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++) {
        if (kind(i, b) != PDBondModel::BOND_FIBER || !f.fitted[i]) continue;
        const double w = weight(i, b) * alpha[f.cls(i)];
        set_build_weight(i, b, w);
        if (!(w > 0.0)) f.unused_fiber.emplace_back(i, b);
      }

  std::vector<double> rest(5 * nclass, 0.0);
  f.rest.assign(5 * nclass, 0.0);
  std::vector<double> &rest_all = f.rest;
  double m[5];
  if (fibers)
    for_each_bond_end(PDBondModel::BOND_FIBER, [&](const BondEnd &e, int i, int b) {
      if (bulk[e.node] <= 0.0) return;
      const double r = r0(i, b);
      pdfrac::direction_moments(e.dx / r, e.dy / r, m);
      const double k =
          vfrac[e.node] * vfrac[e.other] * fit_stiffness(f, e, i, b, PDBondModel::BOND_FIBER);
      for (int q = 0; q < 5; q++) rest[5 * f.cls(e.node) + q] -= k * m[q];
    });
  MPI_Allreduce(rest.data(), rest_all.data(), 5 * nclass, MPI_DOUBLE, MPI_SUM, world);
  for (int c = 0; c < nclass; c++)
    for (int q = 0; q < 5; q++) rest_all[5 * c + q] += 2.0 * f.qbar[5 * c + q] * bulk_volume_all[c];
}

// the matrix factors of each class, by Newton's method on the five moment equations,
// damped: a step is halved until it lowers the residual (the factors' floor makes the
// equations piecewise linear)
void FixPDFamily::fit_matrix_factors(LaminaFit &f)
{
  const int nclass = f.nclass;
  const double *vfrac = atom->vfrac;
  const std::vector<double> &bulk = f.bulk;

  static_assert(sizeof(pdfrac::MomentFitSums) == 30 * sizeof(double), "30 doubles");
  std::vector<pdfrac::MomentFitSums> sums(nclass), sums_all(nclass);
  double m[5];
  auto evaluate = [&](const std::vector<double> &coef) {
    for (auto &s : sums) s.clear();
    for_each_bond_end(PDBondModel::BOND_MATRIX, [&](const BondEnd &e, int i, int b) {
      if (bulk[e.node] <= 0.0) return;
      const double r = r0(i, b);
      pdfrac::direction_moments(e.dx / r, e.dy / r, m);
      const double krv =
          vfrac[e.node] * vfrac[e.other] * fit_stiffness(f, e, i, b, PDBondModel::BOND_MATRIX);
      sums[f.cls(e.node)].add(krv, &coef[5 * f.cls(e.node)], m);
    });
    MPI_Allreduce(&sums[0].moments[0], &sums_all[0].moments[0], 30 * nclass, MPI_DOUBLE, MPI_SUM,
                  world);
  };
  f.a.assign(5 * nclass, 0.0);
  std::vector<double> &a = f.a;
  pdfrac::DampedMomentNewton newton(f.bulk_volume, f.rest, sums_all);
  newton.solve(a, evaluate, kMaxNewtonSteps);
  warn_lamina_residual(f, sums_all);
}

// a class whose matrix factors leave a residual: warned, the stiffness reached is logged
void FixPDFamily::warn_lamina_residual(const LaminaFit &f,
                                       const std::vector<pdfrac::MomentFitSums> &sums_all)
{
  const int nclass = f.nclass;
  const std::vector<double> &bulk_volume_all = f.bulk_volume;
  std::vector<double> residual(nclass, 0.0);
  for (int c = 0; c < nclass; c++) {
    if (!(bulk_volume_all[c] > 0.0)) continue;
    residual[c] = pdfrac::moment_fit_residual(sums_all[c], &f.rest[5 * c]);
    if (residual[c] > 1.0e-9 && comm->me == 0)
      error->warning(FLERR,
                     "Pair coeff pd/bond lamina: the matrix bonds of lamina class {} (type {}) "
                     "cannot carry all of the stiffness Qbar the fiber bonds leave to them on "
                     "this node set while every matrix weight stays at least {} of its kernel "
                     "value (residual {:.3g} of the largest component); the stiffness reached is "
                     "logged below: a larger m = delta/dx (4 or more) fits it exactly",
                     c, c % atom->ntypes + 1, pdfrac::kMatrixFactorFloor, residual[c]);
  }
}

// the matrix weights: the mean of the two ends' factors (1 for nodes not fitted)
void FixPDFamily::set_matrix_weights(LaminaFit &f)
{
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      if (kind(i, b) != PDBondModel::BOND_MATRIX) continue;
      const int j = (int) partner[i][b];
      if (!f.fitted[i] && !f.fitted[j]) continue;
      const double r = r0(i, b);
      const double n1 = (x[j][0] - x[i][0]) / r, n2 = (x[j][1] - x[i][1]) / r;
      set_build_weight(i, b,
                       weight(i, b) * 0.5 * (f.matrix_end(i, n1, n2) + f.matrix_end(j, n1, n2)));
    }
}

// with the surface correction, nodes short of a full family are raised to the mean
// stiffness sum of the bulk nodes of their class, each kind on its own
void FixPDFamily::raise_surface_families(LaminaFit &f)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int nclass = f.nclass;
  const double *vfrac = atom->vfrac;
  const std::vector<double> &bulk = f.bulk;
  for (int kind_now : {PDBondModel::BOND_MATRIX, PDBondModel::BOND_FIBER}) {
    if (kind_now == PDBondModel::BOND_FIBER && !fibers) continue;
    std::vector<double> sum(nall, 0.0);
    for_each_bond_end(kind_now, [&](const BondEnd &e, int i, int b) {
      sum[e.node] += fit_stiffness(f, e, i, b, kind_now) * vfrac[e.other];
    });
    reverse_sum_array(sum.data());
    std::vector<double> mean(nclass, 0.0), mean_all(nclass, 0.0);
    for (int i = 0; i < nlocal; i++)
      if (bulk[i] > 0.0) mean[f.cls(i)] += vfrac[i] * sum[i];
    MPI_Allreduce(mean.data(), mean_all.data(), nclass, MPI_DOUBLE, MPI_SUM, world);
    std::vector<double> factor(nall, 1.0);
    for (int i = 0; i < nlocal; i++)
      if (f.fitted[i] && bulk[i] <= 0.0 && sum[i] > 0.0)
        factor[i] = mean_all[f.cls(i)] / f.bulk_volume[f.cls(i)] / sum[i];
    forward_array(factor.data(), 1);
    for (int i = 0; i < nlocal; i++)
      for (int b = 0; b < nbond[i]; b++)
        if (kind(i, b) == kind_now)
          set_build_weight(i, b, weight(i, b) * 0.5 * (factor[i] + factor[(int) partner[i][b]]));
  }
}

// what the fit did, for the report
void FixPDFamily::record_lamina_fit(const LaminaFit &f)
{
  const int nlocal = atom->nlocal;
  const int nclass = f.nclass;
  const double *vfrac = atom->vfrac;
  const std::vector<double> &bulk = f.bulk;
  lamina_fit_factors.assign(2 * nclass, 0.0);
  lamina_fit_band.assign(nclass, 0.0);
  std::vector<double> fmin(nclass, 1.0e300), fmax(nclass, -1.0e300), wmax(nclass, 0.0);
  for (int i = 0; i < nlocal; i++)
    if (bulk[i] > 0.0)
      wmax[f.cls(i)] = MAX(wmax[f.cls(i)], f.band[i] / f.model->node_spacing(vfrac[i]));
  for_each_bond_end(PDBondModel::BOND_MATRIX, [&](const BondEnd &e, int i, int b) {
    if (bulk[e.node] <= 0.0) return;
    const double r = r0(i, b);
    const double fe = f.matrix_end(e.node, e.dx / r, e.dy / r);
    fmin[f.cls(e.node)] = MIN(fmin[f.cls(e.node)], fe);
    fmax[f.cls(e.node)] = MAX(fmax[f.cls(e.node)], fe);
  });
  std::vector<double> fmin_all(nclass), fmax_all(nclass);
  MPI_Allreduce(fmin.data(), fmin_all.data(), nclass, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(fmax.data(), fmax_all.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(wmax.data(), lamina_fit_band.data(), nclass, MPI_DOUBLE, MPI_MAX, world);
  for (int c = 0; c < nclass; c++) {
    lamina_fit_factors[2 * c] = fmin_all[c];
    lamina_fit_factors[2 * c + 1] = fmax_all[c];
  }
}

/* ----------------------------------------------------------------------
   bonds that the build made but that are none (not broken: the nodes never count them);
   (row, bond) pairs in row order, bonds ascending within a row
------------------------------------------------------------------------- */

void FixPDFamily::drop_build_bonds(const std::vector<std::pair<int, int>> &bonds)
{
  bigint dropped = 0, dropped_all = 0;
  for (size_t k = bonds.size(); k-- > 0;) {
    const int i = bonds[k].first, b = bonds[k].second, last = nbond[i] - 1;
    partner[i][b] = partner[i][last];
    if (nofail_direct) nofail_direct[i][b] = nofail_direct[i][last];
    if (build_indexed)
      build_index[i][b] = build_index[i][last];
    else {
      r0_direct[i][b] = r0_direct[i][last];
      weight_direct[i][b] = weight_direct[i][last];
    }
    nbond[i] = last;
    dropped++;
  }
  MPI_Allreduce(&dropped, &dropped_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  nbond_total -= dropped_all;
}

/* ----------------------------------------------------------------------
   every lamina class measured on its bulk nodes after the scaling: the stiffness its
   families have (the direction moments of all its bonds) against Qbar, and the fracture
   energies bond by bond
------------------------------------------------------------------------- */

void FixPDFamily::report_lamina(PDBondModel *model)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;

  std::vector<pdfrac::LaminaTarget> target;
  std::vector<char> lamina;
  if (!lamina_targets(model, false, target, lamina)) {
    lamina_fit_factors.clear();
    lamina_fit_band.clear();
    return;
  }
  const int nclass = scaling->scale_classes();
  auto cls = [&](int i) { return scaling->scale_class(i); };

  // bulk nodes as found before the scaling; per class: volume, nodes, moments (5), fiber
  // bonds, energies (fiber across, along; matrix across, along)
  if ((int) lamina_bulk.size() < nall) return;
  constexpr int W = kReportSums;
  const std::vector<double> acc_all = measure_lamina_bulk(model, target);

  // each class's target from one of its nodes (the same on every node of the class)
  std::vector<double> info(9 * nclass, -1.0e300), info_all(9 * nclass);
  for (int i = 0; i < nlocal; i++)
    if (lamina[i]) {
      double *v = &info[9 * cls(i)];
      const auto &t = target[i];
      for (int q = 0; q < 5; q++) v[q] = t.qbar[q];
      v[5] = t.fit_moments ? 1.0 : 0.0;
      v[6] = t.g_matrix;
      v[7] = t.g_fiber_bonds;
      v[8] = 1.0;
    }
  MPI_Allreduce(info.data(), info_all.data(), 9 * nclass, MPI_DOUBLE, MPI_MAX, world);

  for (int c = 0; c < nclass; c++) {
    const double *v = &info_all[9 * c];
    const double *a = &acc_all[W * c];
    if (v[8] < 0.5 || !(a[0] > 0.0)) continue;
    pdfrac::LaminaFitReport r;
    r.fitted = v[5] > 0.5;
    r.bulk_nodes = a[1];
    for (int q = 0; q < 5; q++) {
      r.target[q] = v[q];
      r.achieved[q] = a[2 + q] / a[0];
    }
    const bool fit_known = r.fitted && (int) lamina_fit_factors.size() == 2 * nclass;
    r.matrix_factor_min = fit_known ? lamina_fit_factors[2 * c] : 0.0;
    r.matrix_factor_max = fit_known ? lamina_fit_factors[2 * c + 1] : 0.0;
    r.fiber_band_max = fit_known ? lamina_fit_band[c] : 0.0;
    r.fiber_bonds_per_node = a[7] / a[1];
    r.fiber_energy_across = v[7] > 0.0 ? a[8] / a[0] / v[7] : 0.0;
    r.fiber_energy_along = v[6] > 0.0 ? a[9] / a[0] / v[6] : 0.0;
    r.matrix_energy_across = v[6] > 0.0 ? a[10] / a[0] / v[6] : 0.0;
    r.matrix_energy_along = v[6] > 0.0 ? a[11] / a[0] / v[6] : 0.0;
    scaling->report_lamina(c, r);
  }
}

// report_lamina's sums over the bulk nodes of each class (kReportSums per class, summed
// over the ranks)
std::vector<double>
FixPDFamily::measure_lamina_bulk(PDBondModel *model,
                                 const std::vector<pdfrac::LaminaTarget> &target)
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const double *vfrac = atom->vfrac;
  const int nclass = scaling->scale_classes();
  auto cls = [&](int i) { return scaling->scale_class(i); };
  const std::vector<double> &bulk = lamina_bulk;
  constexpr int W = kReportSums;
  std::vector<double> acc(W * nclass, 0.0), acc_all(W * nclass, 0.0);
  for (int i = 0; i < nlocal; i++)
    if (bulk[i] > 0.0) {
      acc[W * cls(i)] += vfrac[i];
      acc[W * cls(i) + 1] += 1.0;
    }
  double m[5];
  for_each_bond_end(-1, [&](const BondEnd &e, int i, int b) {
    const int n = e.node, o = e.other;
    const double dx = e.dx, dy = e.dy;
    if (bulk[n] <= 0.0) return;
    const int k_now = kind(i, b);
    const double r = r0(i, b);
    const double k = model->bond_stiffness(type[n], type[o], k_now) * weight(i, b) * r;
    const double vv = vfrac[n] * vfrac[o];
    pdfrac::direction_moments(dx / r, dy / r, m);
    double *a = &acc[W * cls(n)];
    for (int q = 0; q < 5; q++) a[2 + q] += 0.5 * k * vv * m[q];
    const auto &t = target[n];
    const double across = std::fabs(dx * t.cos_phi + dy * t.sin_phi);
    const double along = std::fabs(-dx * t.sin_phi + dy * t.cos_phi);
    // G = 1/4 sum_j c w s0^2 |xi| |xi . normal| V_j per bulk node (volume weighted)
    if (k_now == PDBondModel::BOND_FIBER) {
      a[7] += 1.0;
      const double g = 0.25 * k * t.s0_fiber * t.s0_fiber * vv;
      a[8] += g * across;
      a[9] += g * along;
    } else {
      const double g = 0.25 * k * t.s0_matrix * t.s0_matrix * vv;
      a[10] += g * across;
      a[11] += g * along;
    }
  });
  MPI_Allreduce(acc.data(), acc_all.data(), W * nclass, MPI_DOUBLE, MPI_SUM, world);
  return acc_all;
}
