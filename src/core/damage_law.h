/* PDFRAC: when does a bond break? Critical-stretch laws, irreversible.
   The bond loop is templated on the law, so the choice costs nothing per bond.
   Lamina types (core/lamina.h): a fiber bond is a bond of its own next to the matrix bond
   between the same nodes, with its own s0 in its coefficient entry; the same laws decide
   for each kind. */
#ifndef PDFRAC_CORE_DAMAGE_LAW_H
#define PDFRAC_CORE_DAMAGE_LAW_H

namespace pdfrac {

// Silling's critical stretch: the bond carries no force from the moment s > s0
// (mu(t) = 0 if s(t') > s0 for any t' <= t, t included)
struct CriticalStretch {
  static constexpr bool breaks_before_force = true;
  static constexpr bool uses_damage = false;
  static constexpr bool tracks_node_s0 = false;
  static constexpr bool tracks_min_stretch = false;
  static bool breaks(double s, double s0) { return s > s0; }
};

// LAMMPS peri/pmb: the bond carries the force of this step, then breaks if
// s > min(s0_i, s0_j), where each node's s0 is from the previous step:
//   s0_i = max over intact bonds of (s00 - alpha * s)  (i.e. s00 - alpha * s_min)
struct PmbCriticalStretch {
  static constexpr bool breaks_before_force = false;
  static constexpr bool uses_damage = false;
  static constexpr bool tracks_node_s0 = true;
  static constexpr bool tracks_min_stretch = false;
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
// the previous step
struct DamageRaisedCriticalStretch {
  static constexpr bool breaks_before_force = true;
  static constexpr bool uses_damage = true;
  static constexpr bool tracks_node_s0 = false;
  static constexpr bool tracks_min_stretch = false;
  static double threshold(double s0, double phi, double beta, double phi_c)
  {
    return phi > phi_c ? s0 * (1.0 + beta * (phi - phi_c)) : s0;
  }
};

}    // namespace pdfrac

#endif
