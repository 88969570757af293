/* PDFRAC: names of the rules for bonds across resolutions */

#include "core/horizon_rule.h"

#include <cmath>
#include <utility>

namespace pdfrac {

const char *horizon_rule_name(HorizonRule rule)
{
  switch (rule) {
  case HorizonRule::Min:
    return "min";
  case HorizonRule::Max:
    return "max";
  case HorizonRule::Mean:
    return "mean";
  default:
    return "dual";
  }
}

std::vector<std::string> horizon_rule_names()
{
  return {"min", "max", "mean", "dual"};
}

bool parse_horizon_rule(const std::string &word, HorizonRule &rule)
{
  for (HorizonRule r : {HorizonRule::Min, HorizonRule::Max, HorizonRule::Mean, HorizonRule::Dual})
    if (word == horizon_rule_name(r)) {
      rule = r;
      return true;
    }
  return false;
}

}    // namespace pdfrac

/* ----------------------------------------------------------------------
   the patch-test correction (see the header)
------------------------------------------------------------------------- */

namespace pdfrac {

// the independent components of e^3: xxx, xxy, xyy, yyy in 2D; the ten of a symmetric
// third-order tensor in 3D
int third_moment_terms(int dimension, const double e[3], double *q)
{
  if (dimension == 2) {
    q[0] = e[0] * e[0] * e[0];
    q[1] = e[0] * e[0] * e[1];
    q[2] = e[0] * e[1] * e[1];
    q[3] = e[1] * e[1] * e[1];
    return 4;
  }
  int n = 0;
  for (int a = 0; a < 3; a++)
    for (int b = a; b < 3; b++)
      for (int c = b; c < 3; c++) q[n++] = e[a] * e[b] * e[c];
  return n;
}

namespace {
  int cube(int dimension, const double e[3], double *q)
  {
    return third_moment_terms(dimension, e, q);
  }

  struct MomentMap {
    int nowned, nnodes, nc;    // nc: components of a third moment
    const std::vector<PatchBond> &bonds;
    const std::vector<char> &held;    // the nodes whose third moment is to vanish
    PatchComm &comm;
    std::vector<double> q;    // nc per bond
    // each node's row scale (owned nodes; empty: 1): the solver works on W M, whose rows
    // are of one size (nodes of different spacings have stiffnesses of different sizes)
    std::vector<double> row_scale;
    // T = W M g: the (scaled) third moments of factor changes g (per bond), at the held nodes
    void apply(const std::vector<double> &g, std::vector<double> &t) const
    {
      t.assign(nc * (size_t) nnodes, 0.0);
      for (size_t b = 0; b < bonds.size(); b++)
        for (int c = 0; c < nc; c++) {
          t[nc * bonds[b].i + c] += g[b] * bonds[b].k_i * q[nc * b + c];
          t[nc * bonds[b].j + c] -= g[b] * bonds[b].k_j * q[nc * b + c];
        }
      if (nnodes > nowned) comm.sum_to_owners(t.data(), nc);
      for (int i = 0; i < nnodes; i++)
        for (int c = 0; c < nc; c++)
          t[nc * i + c] *= (i >= nowned || !held[i]) ? 0.0 : row_scale.empty() ? 1.0 : row_scale[i];
    }
    // g = (W M)^T lambda (lambda: the owners' entries)
    void transpose(const std::vector<double> &lambda, std::vector<double> &g) const
    {
      std::vector<double> l(nc * (size_t) nnodes, 0.0);
      for (int i = 0; i < nowned; i++)
        for (int c = 0; c < nc; c++)
          l[nc * i + c] = lambda[nc * i + c] * (row_scale.empty() ? 1.0 : row_scale[i]);
      if (nnodes > nowned) comm.copy_to_copies(l.data(), nc);
      g.assign(bonds.size(), 0.0);
      for (size_t b = 0; b < bonds.size(); b++)
        for (int c = 0; c < nc; c++)
          g[b] += q[nc * b + c] *
                  (bonds[b].k_i * l[nc * bonds[b].i + c] - bonds[b].k_j * l[nc * bonds[b].j + c]);
    }
    // 1 / sqrt of each node's diagonal of M M^T, sum_b (k q_b)^2 over its bonds
    void scale_rows()
    {
      std::vector<double> diag(nnodes, 0.0);
      for (size_t b = 0; b < bonds.size(); b++) {
        double q2 = 0.0;
        for (int c = 0; c < nc; c++) q2 += q[nc * b + c] * q[nc * b + c];
        diag[bonds[b].i] += bonds[b].k_i * bonds[b].k_i * q2;
        diag[bonds[b].j] += bonds[b].k_j * bonds[b].k_j * q2;
      }
      if (nnodes > nowned) comm.sum_to_owners(diag.data(), 1);
      row_scale.assign(nowned, 1.0);
      for (int i = 0; i < nowned; i++)
        if (diag[i] > 0.0) row_scale[i] = 1.0 / std::sqrt(diag[i] / nc);
    }
    // the largest moment of scaled residuals r, unscaled
    double largest_unscaled(const std::vector<double> &r) const
    {
      std::vector<double> u(r);
      for (int i = 0; i < nowned && !row_scale.empty(); i++)
        for (int c = 0; c < nc; c++) u[nc * i + c] /= row_scale[i];
      return largest_moment(u);
    }
    // over the owned entries of all processes
    double dot(const std::vector<double> &a, const std::vector<double> &b) const
    {
      double s = 0.0;
      for (size_t k = 0; k < nc * (size_t) nowned; k++) s += a[k] * b[k];
      return comm.sum_all(s);
    }
    // the largest norm of a node's third moment
    double largest_moment(const std::vector<double> &t) const
    {
      double m = 0.0;
      for (size_t i = 0; i < nc * (size_t) nowned; i += nc) {
        double s = 0.0;
        for (int c = 0; c < nc; c++) s += t[i + c] * t[i + c];
        m = std::fmax(m, std::sqrt(s));
      }
      return comm.max_all(m);
    }
  };
}    // namespace

PatchCorrection patch_correction(int dimension, int nnodes, const std::vector<PatchBond> &bonds,
                                 const std::vector<char> &held, double tol, int max_iterations)
{
  PatchComm serial;
  return patch_correction(dimension, nnodes, nnodes, bonds, held, tol, max_iterations, serial);
}

PatchCorrection patch_correction(int dimension, int nowned, int nnodes,
                                 const std::vector<PatchBond> &bonds, const std::vector<char> &held,
                                 double tol, int max_iterations, PatchComm &comm,
                                 std::vector<double> fixed)
{
  const int nc = dimension == 2 ? 4 : 10;
  MomentMap map{nowned, nnodes, nc, bonds, held, comm, std::vector<double>(nc * bonds.size())};
  for (size_t b = 0; b < bonds.size(); b++) cube(dimension, bonds[b].e, &map.q[nc * b]);
  const std::vector<double> ones(bonds.size(), 1.0);
  std::vector<double> t0, g, w;
  map.apply(ones, t0);
  if (!fixed.empty()) {
    // (the listed bonds' moments are owners' sums already: add the others' the same way)
    fixed.resize(nc * (size_t) nnodes, 0.0);
    if (nnodes > nowned) comm.sum_to_owners(fixed.data(), nc);
    for (int i = 0; i < nowned; i++)
      if (held[i])
        for (int c = 0; c < nc; c++) t0[nc * i + c] += fixed[nc * i + c];
  }
  const double before = map.largest_moment(t0);
  PatchCorrection out{ones, 0.0, 0};
  if (before == 0.0) return out;
  // CGLS on min |M g + T0| (every process runs the same iterations): the least-norm factor
  // changes that zero the moments where they can be zeroed, bounded where a node's listed
  // bonds cannot cancel all of its moment
  map.scale_rows();
  std::vector<double> r(t0.size()), s_bond, p_bond, q;
  for (int i = 0; i < nowned; i++)
    for (int c = 0; c < nc; c++) r[nc * i + c] = -t0[nc * i + c] * map.row_scale[i];
  g.assign(bonds.size(), 0.0);
  auto bond_dot = [&](const std::vector<double> &a, const std::vector<double> &b) {
    double sum = 0.0;
    for (size_t k = 0; k < a.size(); k++) sum += a[k] * b[k];
    return comm.sum_all(sum);
  };
  map.transpose(r, s_bond);
  p_bond = s_bond;
  double gamma = bond_dot(s_bond, s_bond);
  const double gamma0 = gamma;
  while (out.iterations < max_iterations && gamma > 0.0) {
    map.apply(p_bond, q);
    const double qq = map.dot(q, q);
    if (!(qq > 0.0)) break;
    const double alpha = gamma / qq;
    for (size_t k = 0; k < g.size(); k++) g[k] += alpha * p_bond[k];
    for (size_t k = 0; k < r.size(); k++) r[k] -= alpha * q[k];
    out.iterations++;
    if (map.largest_unscaled(r) <= tol * before) break;
    map.transpose(r, s_bond);
    const double gamma_new = bond_dot(s_bond, s_bond);
    // (an inconsistent rest: the gradient vanishes while the moments do not)
    if (gamma_new <= tol * tol * gamma0) break;
    for (size_t k = 0; k < g.size(); k++) p_bond[k] = s_bond[k] + (gamma_new / gamma) * p_bond[k];
    gamma = gamma_new;
  }
  for (size_t b = 0; b < bonds.size(); b++) out.beta[b] = 1.0 + g[b];
  map.row_scale.clear();
  map.apply(out.beta, w);
  for (size_t k = 0; !fixed.empty() && k < nc * (size_t) nowned; k++)
    if (held[k / nc]) w[k] += fixed[k];
  out.residual = map.largest_moment(w) / before;
  return out;
}

double critical_stretch_ratio(double h_ref, double h)
{
  return std::sqrt(h_ref / h);
}

}    // namespace pdfrac
