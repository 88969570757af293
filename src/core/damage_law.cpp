#include "core/damage_law.h"

#include <cstdio>

namespace pdfrac {

namespace {
  template <class L> DamageLaw make_law(int index)
  {
    return DamageLaw{index,          L::name(),         L::labelled,
                     L::kParams,     L::params(),       L::breaks_before_force,
                     L::uses_damage, L::tracks_node_s0, L::tracks_min_stretch,
                     &L::plain};
  }

  void add_laws(std::vector<DamageLaw> &, LawList<>) {}
  template <class L, class... Rest> void add_laws(std::vector<DamageLaw> &laws, LawList<L, Rest...>)
  {
    static_assert(L::kParams <= kMaxDamageParams, "a damage law has at most kMaxDamageParams");
    laws.push_back(make_law<L>((int) laws.size()));
    add_laws(laws, LawList<Rest...>());
  }

  std::string number(double v)
  {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.15g", v);
    return buf;
  }
}    // namespace

const std::vector<DamageLaw> &damage_laws()
{
  static const std::vector<DamageLaw> laws = [] {
    std::vector<DamageLaw> all;
    add_laws(all, DamageLaws());
    return all;
  }();
  return laws;
}

const DamageLaw *find_damage_law(const std::string &name)
{
  for (const auto &law : damage_laws())
    if (law.name && name == law.name) return &law;
  return nullptr;
}

std::vector<std::string> damage_law_names()
{
  std::vector<std::string> names;
  for (const auto &law : damage_laws())
    if (law.name) names.emplace_back(law.name);
  return names;
}

std::string DamageLaw::usage() const
{
  std::string text;
  for (int k = 0; k < nparams; k++) {
    if (k) text += " ";
    text += labelled ? std::string(params[k].label) + " <" + params[k].label + ">"
                     : std::string(params[k].label);
  }
  return text;
}

bool damage_value_ok(const DamageParam &p, double v)
{
  if (!(p.lo_open ? v > p.lo : v >= p.lo)) return false;
  if (p.hi != HUGE_VAL && !(p.hi_open ? v < p.hi : v <= p.hi)) return false;
  return !p.integer || v == std::floor(v);
}

std::string damage_value_expected(const DamageParam &p)
{
  std::string range;
  if (p.hi == HUGE_VAL)
    range = std::string(p.lo_open ? "> " : ">= ") + number(p.lo);
  else
    range = std::string("in ") + (p.lo_open ? "(" : "[") + number(p.lo) + "," + number(p.hi) +
            (p.hi_open ? ")" : "]");
  return p.integer ? "an integer " + range : range;
}

}    // namespace pdfrac
