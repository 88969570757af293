/* PDFRAC: names of the rules for bonds across resolutions */

#include "core/horizon_rule.h"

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
