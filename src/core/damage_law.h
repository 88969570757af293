/* PDFRAC: when does a bond break? Critical-stretch laws, irreversible.
   The bond loop is templated on the law, so the choice costs nothing per bond.
   Lamina types (core/lamina.h): a fiber bond is a bond of its own next to the matrix bond
   between the same nodes, with its own s0 in its coefficient entry; the same laws decide
   for each kind.

   A law is one struct below and one entry of the type list DamageLaws at the end of this
   file. The struct has
     name()                 what follows the pair style's 'damage' keyword (nullptr: a law
                            the pair style picks itself, as for compat pmb)
     kParams, params()      its values after the name (DamageParam: label, allowed range)
     labelled               the values come as "label value" pairs, else in the order given
     breaks_before_force    Silling's order (the bond carries no force in the step it breaks)
                            or peri/pmb's (force, then break)
     uses_damage            it needs each node's damage at the previous step
     tracks_node_s0         it needs each node's critical stretch of the previous step
     tracks_min_stretch     (with tracks_node_s0) kept as each node's smallest stretch
     threshold(v, s0, nodes, i, j, kind)   a breaks_before_force law: the bond's critical
                            stretch from its coefficient's s0, the law's values v and the
                            node state that nodes gives (damage(i), id(i)); kind 0 matrix,
                            1 fiber
     plain(v)               the values make it Silling's law (the loop then runs that one)
   The pair style parses the values from params(), keeps the node state the flags ask
   for, writes the law's name and values to restart files, and maps the law to the loop's
   instantiation through DamageLaws: nothing else names a law. */
#ifndef PDFRAC_CORE_DAMAGE_LAW_H
#define PDFRAC_CORE_DAMAGE_LAW_H

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace pdfrac {

// one value of a law: its label, what it is, and its allowed range (lo, hi; open or closed
// ends; hi = HUGE_VAL: no upper end); integer: a whole number
struct DamageParam {
  const char *label;
  const char *meaning;
  double lo, hi;
  bool lo_open, hi_open, integer;
};

// the most values any law has
static constexpr int kMaxDamageParams = 4;

// a law without values, in Silling's order
struct PlainLawTraits {
  static constexpr bool labelled = false;
  static constexpr bool breaks_before_force = true;
  static constexpr bool uses_damage = false;
  static constexpr bool tracks_node_s0 = false;
  static constexpr bool tracks_min_stretch = false;
  static constexpr int kParams = 0;
  static const DamageParam *params() { return nullptr; }
  static bool plain(const double *) { return false; }
  static bool breaks(double s, double s0) { return s > s0; }
  template <class Nodes>
  static double threshold(const double *, double s0, const Nodes &, int, int, int)
  {
    return s0;
  }
};

// Silling's critical stretch: the bond carries no force from the moment s > s0
// (mu(t) = 0 if s(t') > s0 for any t' <= t, t included)
struct CriticalStretch : PlainLawTraits {
  static const char *name() { return "critical"; }
};

// LAMMPS peri/pmb: the bond carries the force of this step, then breaks if
// s > min(s0_i, s0_j), where each node's s0 is from the previous step:
//   s0_i = max over intact bonds of (s00 - alpha * s)  (i.e. s00 - alpha * s_min)
// (chosen by compat pmb, which picks one of the three variants for each step)
struct PmbCriticalStretch : PlainLawTraits {
  static const char *name() { return nullptr; }
  static constexpr bool breaks_before_force = false;
  static constexpr bool tracks_node_s0 = true;
  using PlainLawTraits::breaks;
  static bool breaks(double s, double s0i, double s0j) { return s > (s0i < s0j ? s0i : s0j); }
  // peri/pmb from LAMMPS 4 Jul 2026: the same from each node's smallest stretch smin, per
  // bond, so that type-dependent s00 and alpha act (equal to the above when they are uniform)
  static bool breaks_per_bond(double s, double s00, double alpha, double smin_i, double smin_j)
  {
    return s > s00 - alpha * (smin_i > smin_j ? smin_i : smin_j);
  }
  static double node_s0_candidate(double s00, double alpha, double s) { return s00 - alpha * s; }
};

// the same law when every bond has the same s00 and the same alpha > 0: a node's s0 is then
// set by its smallest stretch alone, so the loop keeps max(-s) per node, a running max like
// the candidates', and s0 = s00 + alpha max(-s) is the max of the candidates bit for bit
// (alpha (-s) = -(alpha s) exactly, and rounding is monotonic)
struct PmbUniformCriticalStretch : PmbCriticalStretch {
  static constexpr bool tracks_min_stretch = true;
  static double node_s0(double s00, double alpha, double neg_min_stretch)
  {
    return s00 + alpha * neg_min_stretch;
  }
};

// the same law on a step where no node's s0 can change: with alpha = 0 a node's s0 is the
// largest s00 of its intact bonds, so it only changes after a bond broke
struct PmbFrozenCriticalStretch : PmbCriticalStretch {
  static constexpr bool tracks_node_s0 = false;
};

// critical stretch raised by damage, in the spirit of the Bobaru group's damage-dependent
// s0 (it keeps nodes that have lost most of their bonds from breaking free spuriously):
// s0_eff = s0 (1 + beta max(0, phi - phi_c)), phi = the larger damage of the two nodes at
// the previous step. Values: beta, phi_c
struct DamageRaisedCriticalStretch : PlainLawTraits {
  static const char *name() { return "raised"; }
  static constexpr bool uses_damage = true;
  static constexpr int kParams = 2;
  static const DamageParam *params()
  {
    static const DamageParam p[kParams] = {
        {"beta", "growth of the critical stretch with damage", 0.0, HUGE_VAL, false, false, false},
        {"phi_c", "damage above which it grows", 0.0, 1.0, false, true, false}};
    return p;
  }
  // beta = 0: Silling's law
  static bool plain(const double *v) { return v[0] == 0.0; }
  static double threshold(double s0, double phi, double beta, double phi_c)
  {
    return phi > phi_c ? s0 * (1.0 + beta * (phi - phi_c)) : s0;
  }
  template <class Nodes>
  static double threshold(const double *v, double s0, const Nodes &nodes, int i, int j, int)
  {
    const double phi_i = nodes.damage(i), phi_j = nodes.damage(j);
    return threshold(s0, phi_i > phi_j ? phi_i : phi_j, v[0], v[1]);
  }
};

// splitmix64's finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words whose
// output bits each depend on all input bits
inline std::uint64_t mix64(std::uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// a number in (0, 1) for a bond: from the seed, the IDs of its two nodes (in either order)
// and its kind; the same on every rank and thread and after a restart, nothing stored
inline double bond_uniform(std::uint64_t seed, std::uint64_t id_i, std::uint64_t id_j, int kind)
{
  const std::uint64_t lo = id_i < id_j ? id_i : id_j, hi = id_i < id_j ? id_j : id_i;
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ lo);
  h = mix64(h ^ hi);
  h = mix64(h ^ (std::uint64_t) kind);
  // the top 53 bits, centred in their interval: never 0, never 1
  return ((double) (h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

// Weibull-distributed critical stretch (Weibull 1951), for brittle solids whose strength
// scatters from flaw to flaw: each bond's s0 is the coefficient's s0 times a Weibull
// number of modulus k and scale lambda,
//   s0_bond = s0 lambda (-ln U)^(1/k),  U = bond_uniform(seed, id_i, id_j, kind),
// so P(s0_bond / s0 <= x) = 1 - exp(-(x/lambda)^k). Values: k, scale (lambda), seed
struct WeibullCriticalStretch : PlainLawTraits {
  static const char *name() { return "weibull"; }
  static constexpr bool labelled = true;
  static constexpr int kParams = 3;
  static const DamageParam *params()
  {
    static const DamageParam p[kParams] = {
        {"k", "Weibull modulus", 0.0, HUGE_VAL, true, false, false},
        {"scale", "scale factor of the critical stretch", 0.0, HUGE_VAL, true, false, false},
        {"seed", "seed of the bonds' draws", 1.0, 2147483647.0, false, false, true}};
    return p;
  }
  static double factor(double k, double scale, std::uint64_t seed, std::uint64_t id_i,
                       std::uint64_t id_j, int kind)
  {
    const double u = bond_uniform(seed, id_i, id_j, kind);
    return scale * std::pow(-std::log(u), 1.0 / k);
  }
  template <class Nodes>
  static double threshold(const double *v, double s0, const Nodes &nodes, int i, int j, int kind)
  {
    return s0 * factor(v[0], v[1], (std::uint64_t) v[2], nodes.id(i), nodes.id(j), kind);
  }
};

// the registered laws, once: the run-time table and the loop's dispatch come from this list
template <class... Laws> struct LawList {
};
using DamageLaws = LawList<CriticalStretch, DamageRaisedCriticalStretch, WeibullCriticalStretch,
                           PmbCriticalStretch, PmbUniformCriticalStretch, PmbFrozenCriticalStretch>;

/* ----------------------------------------------------------------------
   dispatch: f.template run<Law>() for the law of DamageLaws at index
------------------------------------------------------------------------- */

namespace detail {
  template <class F> void dispatch_law(int, int, F &, LawList<>) {}
  template <class F, class Law, class... Rest>
  void dispatch_law(int index, int at, F &f, LawList<Law, Rest...>)
  {
    if (index == at)
      f.template run<Law>();
    else
      dispatch_law(index, at + 1, f, LawList<Rest...>());
  }

  template <class Law> int index_of(LawList<>)
  {
    return 0;
  }
  template <class Law, class First, class... Rest> int index_of(LawList<First, Rest...>)
  {
    return std::is_same<Law, First>::value ? 0 : 1 + index_of<Law>(LawList<Rest...>());
  }
}    // namespace detail

// run-time handle to a law: what the pair style keeps after parsing
struct DamageLaw {
  int index;           // position in DamageLaws
  const char *name;    // nullptr: not for the damage keyword
  bool labelled;
  int nparams;
  const DamageParam *params;
  bool breaks_before_force, uses_damage, tracks_node_s0, tracks_min_stretch;
  bool (*plain)(const double *values);

  // which per-node sum the bond loop scatters besides forces, and how threads combine it
  enum NodeSum { SUM_NONE, SUM_MAX, SUM_ADD };
  NodeSum node_sum() const { return tracks_node_s0 ? SUM_MAX : (uses_damage ? SUM_ADD : SUM_NONE); }
  // "k <k> scale <scale> seed <seed>" or "beta phi_c": how its values are given
  std::string usage() const;
};

// the registered laws in the order of DamageLaws
const std::vector<DamageLaw> &damage_laws();
// by name (the damage keyword's); nullptr if unknown or not for the keyword
const DamageLaw *find_damage_law(const std::string &name);
// the law of DamageLaws with this struct
template <class Law> const DamageLaw &damage_law()
{
  return damage_laws()[detail::index_of<Law>(DamageLaws())];
}
// the names the damage keyword takes
std::vector<std::string> damage_law_names();
// is v allowed for p; expected: "> 0", "in [0,1)", "an integer in [1,2147483647]"
bool damage_value_ok(const DamageParam &p, double v);
std::string damage_value_expected(const DamageParam &p);

template <class F> void with_damage_law(const DamageLaw &law, F &f)
{
  detail::dispatch_law(law.index, 0, f, DamageLaws());
}

}    // namespace pdfrac

#endif
