/* PDFRAC: bonds between nodes of different horizons (graded node sets). A rule says
   which pairs are bonds and with what horizon each carries its micromodulus, critical
   stretch and partial volume:
     min, max, mean  one symmetric bond with delta_ij = min, max or mean of delta_i, delta_j
     dual            dual-horizon peridynamics (Ren, Zhuang & Rabczuk 2016, CMAME 318:762):
                     j in the horizon of i is a directed bond of horizon delta_i carrying
                     half of the micromodulus c(delta_i); a pair inside both horizons has
                     both halves. Each directed bond acts on both of its nodes with opposite
                     forces, so momentum is conserved bond by bond under every rule.
   The rules agree where the two horizons are equal (a uniform node set). */
#ifndef PDFRAC_CORE_HORIZON_RULE_H
#define PDFRAC_CORE_HORIZON_RULE_H

#include <algorithm>
#include <string>
#include <vector>

namespace pdfrac {

enum class HorizonRule { Min, Max, Mean, Dual };

const char *horizon_rule_name(HorizonRule rule);
bool parse_horizon_rule(const std::string &word, HorizonRule &rule);
std::vector<std::string> horizon_rule_names();

// one way a pair of nodes interacts: horizon, and the share of c(horizon) it carries
struct HorizonBond {
  double horizon;
  double share;    // 1 for the symmetric rules, 1/2 per directed bond of the dual rule
};

// the (at most two) bonds of a pair with horizons delta_i, delta_j at reference distance
// r0, for a family cutoff cutoff(horizon) (the volume rule's); returns how many
template <class Cutoff>
int horizon_bonds(HorizonRule rule, double delta_i, double delta_j, double r0, Cutoff cutoff,
                  HorizonBond out[2])
{
  if (rule == HorizonRule::Dual) {
    int n = 0;
    if (r0 <= cutoff(delta_i)) out[n++] = HorizonBond{delta_i, 0.5};
    if (r0 <= cutoff(delta_j)) out[n++] = HorizonBond{delta_j, 0.5};
    return n;
  }
  const double h = rule == HorizonRule::Min   ? std::min(delta_i, delta_j)
                   : rule == HorizonRule::Max ? std::max(delta_i, delta_j)
                                              : 0.5 * (delta_i + delta_j);
  if (r0 > cutoff(h)) return 0;
  out[0] = HorizonBond{h, 1.0};
  return 1;
}

}    // namespace pdfrac

#endif
