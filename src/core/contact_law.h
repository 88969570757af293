/* PDFRAC: contact laws, the force that pushes two bodies apart as a function of their
   overlap. A law is one small struct with a name, the coefficients it takes (each > 0),
   its force F(overlap) and its energy U(overlap) = integral_0^overlap F; register it in
   contact_law.cpp. pair_style pd/bond's contact between nodes and fix pd/projectile's
   penalty shell both take their law from here (doc/developer.rst, "Adding a contact law").

   The overlap is the contact distance minus the distance, > 0 in contact: for two nodes
   of pd/bond d - r, with d = min(0.9 |xi0|, 1.35 dx_max) as peri/pmb; for a node in the
   projectile's shell R + h - max(r, R). */
#ifndef PDFRAC_CORE_CONTACT_LAW_H
#define PDFRAC_CORE_CONTACT_LAW_H

#include <cmath>
#include <string>
#include <vector>

namespace pdfrac {

// the most coefficients a law takes
constexpr int kMaxContactCoeffs = 2;

// what a law may need of the two bodies in contact besides the overlap
struct ContactBodies {
  double vi, vj;         // node volumes (1 for a rigid body)
  double c0, horizon;    // the pair's micromodulus and horizon (the pmb law)
  double r_eff;          // effective radius of curvature R_i R_j / (R_i + R_j) (Hertz)
};

// the defaults of a law: a node's share of the pair force and energy goes by its volume
// (atom_style peri's f holds force densities, its energies are per volume)
template <class Law> struct ContactLawBase {
  static constexpr bool from_micromodulus = false;
  static constexpr bool uses_radius = false;
  // force density on node i, F / V_i
  static double force_density(const double *c, const ContactBodies &b, double overlap)
  {
    return Law::force(c, b, overlap) / b.vi;
  }
  // node i's half of the energy per its volume, U / (2 V_i), given its force density
  static double energy_density(const double *c, const ContactBodies &b, double overlap, double)
  {
    return 0.5 * Law::energy(c, b, overlap) / b.vi;
  }
  // the energy at the overlap with the force held constant over a further overlap `excess`
  // (the projectile's shell: a node inside the sphere feels the force at the surface)
  static double energy_continued(const double *c, const ContactBodies &b, double overlap,
                                 double excess)
  {
    return Law::energy(c, b, overlap) + Law::force(c, b, overlap) * excess;
  }
};

// peri/pmb's short-range force (Silling 2005, EMU theory manual; LAMMPS peri/pmb):
// F = 15 c0 V_i V_j overlap / delta, from the pair's micromodulus c0 and horizon delta.
// No coefficients; pair_style pd/bond only (a projectile has no micromodulus)
struct PmbContact : ContactLawBase<PmbContact> {
  static const char *name() { return "pmb"; }
  static constexpr int ncoeffs = 0;
  static const char *coeff_name(int) { return ""; }
  static const char *coeff_meaning(int) { return ""; }
  static constexpr bool from_micromodulus = true;
  static double force(const double *, const ContactBodies &b, double overlap)
  {
    return 15.0 * b.c0 * b.vi * b.vj * overlap / b.horizon;
  }
  static double energy(const double *, const ContactBodies &b, double overlap)
  {
    return 0.5 * 15.0 * b.c0 * b.vi * b.vj * overlap * overlap / b.horizon;
  }
  // the same shares in peri/pmb's order of products (its round-off bit for bit):
  // 15 c0 V_j overlap / delta, and a quarter of that times the overlap
  static double force_density(const double *, const ContactBodies &b, double overlap)
  {
    return (15.0 * b.c0 * b.vj) * (overlap / b.horizon);
  }
  static double energy_density(const double *, const ContactBodies &, double overlap,
                               double force_density)
  {
    return 0.25 * force_density * overlap;
  }
};

// a linear spring of stiffness k (force/distance): F = k overlap, U = k overlap^2 / 2
struct LinearContact : ContactLawBase<LinearContact> {
  static const char *name() { return "linear"; }
  static constexpr int ncoeffs = 1;
  static const char *coeff_name(int) { return "k"; }
  static const char *coeff_meaning(int) { return "spring stiffness, force/distance"; }
  static double force(const double *c, const ContactBodies &, double overlap)
  {
    return c[0] * overlap;
  }
  static double energy(const double *c, const ContactBodies &, double overlap)
  {
    return 0.5 * c[0] * overlap * overlap;
  }
};

// Hertz's elastic spheres (Hertz 1882; Johnson, Contact Mechanics, 1985, ch. 4) with the
// effective modulus E* = 1 / ((1 - nu_1^2) / E_1 + (1 - nu_2^2) / E_2) (pressure):
// F = 4/3 E* sqrt(R_eff) overlap^(3/2), U = 8/15 E* sqrt(R_eff) overlap^(5/2)
struct HertzContact : ContactLawBase<HertzContact> {
  static const char *name() { return "hertz"; }
  static constexpr int ncoeffs = 1;
  static const char *coeff_name(int) { return "E*"; }
  static const char *coeff_meaning(int) { return "effective modulus, pressure"; }
  static constexpr bool uses_radius = true;
  static double force(const double *c, const ContactBodies &b, double overlap)
  {
    return 4.0 / 3.0 * c[0] * std::sqrt(b.r_eff * overlap) * overlap;
  }
  static double energy(const double *c, const ContactBodies &b, double overlap)
  {
    return 8.0 / 15.0 * c[0] * std::sqrt(b.r_eff * overlap) * overlap * overlap;
  }
};

// the projectile's penalty shell as it always was (Hu et al. 2013): F = K overlap^2 with K
// in force/distance^2, U = K overlap^3 / 3 (in the same order of products as before)
struct QuadraticContact : ContactLawBase<QuadraticContact> {
  static const char *name() { return "quadratic"; }
  static constexpr int ncoeffs = 1;
  static const char *coeff_name(int) { return "K"; }
  static const char *coeff_meaning(int) { return "stiffness, force/distance^2"; }
  static double force(const double *c, const ContactBodies &, double overlap)
  {
    return c[0] * overlap * overlap;
  }
  static double energy(const double *c, const ContactBodies &, double overlap)
  {
    return c[0] * overlap * overlap * overlap / 3.0;
  }
  static double energy_continued(const double *c, const ContactBodies &, double overlap,
                                 double excess)
  {
    return c[0] * overlap * overlap * (overlap / 3.0 + excess);
  }
};

// run-time handle to a law: what the LAMMPS styles store after parsing
struct ContactLaw {
  const char *name;
  int ncoeffs;
  const char *coeff_name[kMaxContactCoeffs];
  const char *coeff_meaning[kMaxContactCoeffs];
  bool from_micromodulus;    // needs ContactBodies::c0 and horizon: pair_style pd/bond only
  bool uses_radius;          // needs ContactBodies::r_eff
  double (*force)(const double *c, const ContactBodies &b, double overlap);
  double (*energy)(const double *c, const ContactBodies &b, double overlap);
  double (*energy_continued)(const double *c, const ContactBodies &b, double overlap,
                             double excess);
  double (*force_density)(const double *c, const ContactBodies &b, double overlap);
  double (*energy_density)(const double *c, const ContactBodies &b, double overlap,
                           double force_density);
};

// a law and the coefficients it was given
struct ContactChoice {
  const ContactLaw *law;
  double coeff[kMaxContactCoeffs];
};

// nullptr if unknown
const ContactLaw *find_contact_law(const std::string &name);
std::vector<std::string> contact_law_names();
// the law's place in the table (restart files store it; new laws go at the end), -1 if
// not registered; and the law at a place, nullptr if none
int contact_law_index(const ContactLaw *law);
const ContactLaw *contact_law_at(int index);
// is the value valid for coefficient k of the law (every coefficient is a finite number > 0)
bool contact_coeff_valid(const ContactLaw &law, int k, double value);

// effective radius of curvature of two spheres, R_i R_j / (R_i + R_j) (dx / 4 for two nodes
// of spacing dx taken as spheres of diameter dx)
inline double effective_radius(double ri, double rj)
{
  return ri * rj / (ri + rj);
}

}    // namespace pdfrac

#endif
