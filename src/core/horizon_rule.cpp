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
namespace {

// e^3: its components xxx, xxy, xyy, yyy
void cube(const double e[2], double q[4])
{
  q[0] = e[0] * e[0] * e[0];
  q[1] = e[0] * e[0] * e[1];
  q[2] = e[0] * e[1] * e[1];
  q[3] = e[1] * e[1] * e[1];
}

struct MomentMap {
  int nnodes;
  const std::vector<PatchBond> &bonds;
  const std::vector<char> &held;    // the nodes whose third moment is to vanish
  std::vector<double> q;            // 4 per bond
  // T = M g: the third moments of factor changes g (per bond), at the held nodes
  void apply(const std::vector<double> &g, std::vector<double> &t) const
  {
    t.assign(4 * (size_t) nnodes, 0.0);
    for (size_t b = 0; b < bonds.size(); b++)
      for (int c = 0; c < 4; c++) {
        t[4 * bonds[b].i + c] += g[b] * bonds[b].k_i * q[4 * b + c];
        t[4 * bonds[b].j + c] -= g[b] * bonds[b].k_j * q[4 * b + c];
      }
    for (int i = 0; i < nnodes; i++)
      if (!held[i])
        for (int c = 0; c < 4; c++) t[4 * i + c] = 0.0;
  }
  // g = M^T lambda
  void transpose(const std::vector<double> &lambda, std::vector<double> &g) const
  {
    g.assign(bonds.size(), 0.0);
    for (size_t b = 0; b < bonds.size(); b++)
      for (int c = 0; c < 4; c++)
        g[b] += q[4 * b + c] * (bonds[b].k_i * lambda[4 * bonds[b].i + c] -
                                bonds[b].k_j * lambda[4 * bonds[b].j + c]);
  }
};

double dot(const std::vector<double> &a, const std::vector<double> &b)
{
  double s = 0.0;
  for (size_t k = 0; k < a.size(); k++) s += a[k] * b[k];
  return s;
}

double largest_moment(const std::vector<double> &t)
{
  double m = 0.0;
  for (size_t i = 0; i + 3 < t.size(); i += 4)
    m = std::fmax(m, std::sqrt(t[i] * t[i] + t[i + 1] * t[i + 1] + t[i + 2] * t[i + 2] +
                               t[i + 3] * t[i + 3]));
  return m;
}

}    // namespace

PatchCorrection patch_correction_2d(int nnodes, const std::vector<PatchBond> &bonds,
                                    const std::vector<char> &held, double tol,
                                    int max_iterations)
{
  MomentMap map{nnodes, bonds, held, std::vector<double>(4 * bonds.size())};
  for (size_t b = 0; b < bonds.size(); b++) cube(bonds[b].e, &map.q[4 * b]);
  const std::vector<double> ones(bonds.size(), 1.0);
  std::vector<double> t0, g, w;
  map.apply(ones, t0);
  const double before = largest_moment(t0);
  PatchCorrection out{ones, 0.0, 0};
  if (before == 0.0) return out;
  // conjugate gradients on (M M^T) lambda = -T0
  std::vector<double> lambda(t0.size(), 0.0), r(t0.size()), p, ap;
  for (size_t k = 0; k < r.size(); k++) r[k] = -t0[k];
  p = r;
  double rr = dot(r, r);
  while (out.iterations < max_iterations && std::sqrt(rr) > 0.0) {
    map.transpose(p, w);
    map.apply(w, ap);
    const double alpha = rr / dot(p, ap);
    for (size_t k = 0; k < r.size(); k++) {
      lambda[k] += alpha * p[k];
      r[k] -= alpha * ap[k];
    }
    out.iterations++;
    if (largest_moment(r) <= tol * before) break;
    const double rr_new = dot(r, r);
    for (size_t k = 0; k < r.size(); k++) p[k] = r[k] + (rr_new / rr) * p[k];
    rr = rr_new;
  }
  map.transpose(lambda, g);
  for (size_t b = 0; b < bonds.size(); b++) out.beta[b] = 1.0 + g[b];
  map.apply(out.beta, w);
  out.residual = largest_moment(w) / before;
  return out;
}

}    // namespace pdfrac
