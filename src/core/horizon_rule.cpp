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
    // T = M g: the third moments of factor changes g (per bond), at the held nodes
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
        if (i >= nowned || !held[i])
          for (int c = 0; c < nc; c++) t[nc * i + c] = 0.0;
    }
    // g = M^T lambda (lambda: the owners' entries, given to the copies here)
    void transpose(std::vector<double> &lambda, std::vector<double> &g) const
    {
      if (nnodes > nowned) comm.copy_to_copies(lambda.data(), nc);
      g.assign(bonds.size(), 0.0);
      for (size_t b = 0; b < bonds.size(); b++)
        for (int c = 0; c < nc; c++)
          g[b] += q[nc * b + c] * (bonds[b].k_i * lambda[nc * bonds[b].i + c] -
                                   bonds[b].k_j * lambda[nc * bonds[b].j + c]);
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
  // conjugate gradients on (M M^T) lambda = -T0 (every process runs the same iterations)
  std::vector<double> lambda(t0.size(), 0.0), r(t0.size()), p, ap;
  for (size_t k = 0; k < r.size(); k++) r[k] = -t0[k];
  p = r;
  double rr = map.dot(r, r);
  while (out.iterations < max_iterations && std::sqrt(rr) > 0.0) {
    map.transpose(p, w);
    map.apply(w, ap);
    const double alpha = rr / map.dot(p, ap);
    for (size_t k = 0; k < r.size(); k++) {
      lambda[k] += alpha * p[k];
      r[k] -= alpha * ap[k];
    }
    out.iterations++;
    if (map.largest_moment(r) <= tol * before) break;
    const double rr_new = map.dot(r, r);
    for (size_t k = 0; k < r.size(); k++) p[k] = r[k] + (rr_new / rr) * p[k];
    rr = rr_new;
  }
  map.transpose(lambda, g);
  for (size_t b = 0; b < bonds.size(); b++) out.beta[b] = 1.0 + g[b];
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
