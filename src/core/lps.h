/* PDFRAC: the linear peridynamic solid (LPS), the ordinary state-based model of
   Silling, Epton, Weckner, Xu & Askari 2007 (J Elasticity 88:151), in 3D and in the 2D
   plane-stress and plane-strain forms (Le, Chan & Schwartz 2014, IJNME 98:547), free of
   LAMMPS. Small functions on one node's family and one bond: the pair style builds its
   loops from them. Notation: xi = |xi| the reference bond length (r0), e = |y| - |xi| the
   extension, omega the influence function, V_j w_j node j's volume times its partial-volume
   factor, d the dimension of the model.

     weighted volume  m_i = sum_j omega |xi|^2 V_j w_j
     dilatation       theta_i = (d / m_i) sum_j omega |xi| e V_j w_j
     deviatoric ext.  e^d = e - theta_i |xi| / d
     force state      t_ij = (omega / m_i) [(d kappa - (d+2) G) theta_i |xi| + d(d+2) G e]
     energy density   W_i = kappa theta_i^2 / 2
                            + (d(d+2) G / (2 m_i)) sum_j omega (e^d)^2 V_j w_j

   kappa is the bulk modulus of the model's dimension (3D: K; plane strain: lambda + G;
   plane stress: E / (2 (1 - nu))). In 3D, t is Silling's 3 K theta omega x / m + 15 G
   omega e^d / m; in 2D the factors 3 and 15 become 2 and 8. Under a homogeneous strain
   eps on a full (isotropic) family these give theta = tr eps and
   W = kappa (tr eps)^2 / 2 + G eps_dev : eps_dev, the classical energy density. */
#ifndef PDFRAC_CORE_LPS_H
#define PDFRAC_CORE_LPS_H

#include "core/material.h"

#include <string>
#include <vector>

namespace pdfrac {

// ---- moduli ----

struct LpsModuli {
  Model model;
  int dimension;    // d: 3 in 3D, 2 in plane stress and plane strain
  double kappa;     // bulk modulus of the d-dimensional solid (the W = kappa theta^2 / 2 one)
  double shear;     // G = mu
};

// from Young's modulus and Poisson's ratio; nu must satisfy lps_poisson_admissible()
LpsModuli lps_moduli(Model model, double youngs, double poisson);
// from the 3D bulk modulus K and shear modulus G (peri/lps's pair_coeff); in 2D the
// in-plane kappa follows from K and G (plane strain K + G/3, plane stress 9KG/(3K+4G))
LpsModuli lps_moduli_from_bulk_shear(Model model, double bulk, double shear);
// the Poisson ratios with positive kappa and G: -1 < nu < 1/2 (plane stress: nu <= 1/2,
// which keeps the 3D solid it stands for stable)
bool lps_poisson_admissible(Model model, double poisson);

// the two coefficients of the force state, t = (omega/m)(A theta |xi| + B e):
//   A = d kappa - (d+2) G  (3D: 3K - 5G, 2D: 2 kappa - 4G),  B = d (d+2) G  (15G, 8G)
inline double lps_dilatation_coefficient(const LpsModuli &moduli)
{
  const int d = moduli.dimension;
  return d * moduli.kappa - (d + 2) * moduli.shear;
}
inline double lps_deviatoric_coefficient(const LpsModuli &moduli)
{
  const int d = moduli.dimension;
  return d * (d + 2) * moduli.shear;
}

// ---- influence functions ----

// omega(|xi|), the weight of a bond in m, theta and t. The model is unchanged when omega
// is multiplied by a constant (m, t/m and W scale it away), so only the shape matters;
// peri/lps's 1/|xi| is kept as it is, for round-off agreement. A new one is a struct
// with a name and a value; register it in lps.cpp.
struct UnitInfluence {
  static const char *name() { return "unit"; }
  static double value(double, double) { return 1.0; }
};

// peri/lps's default (LAMMPS PairPeri::influence_function): 1/|xi|, with its guard
// 1/2.2204e-16 at |xi| below 2.2204e-16
struct InverseInfluence {
  static const char *name() { return "inverse"; }
  static double value(double xi, double)
  {
    const double near_zero = 2.2204e-16;
    return xi < near_zero ? 1.0 / near_zero : 1.0 / xi;
  }
};

// exp(-|xi|^2 / delta^2) (Seleson & Parks 2011, Int J Multiscale Comput Eng 9:689;
// Peridigm's "Gaussian")
struct GaussianInfluence {
  static const char *name() { return "gaussian"; }
  static double value(double xi, double delta);
};

// 1 - |xi|/delta (the conical weight)
struct ConicalInfluence {
  static const char *name() { return "conical"; }
  static double value(double xi, double delta) { return xi < delta ? 1.0 - xi / delta : 0.0; }
};

// run-time handle: what the pair style stores after parsing
struct Influence {
  const char *name;
  double (*value)(double xi, double delta);
};

// nullptr if unknown
const Influence *find_influence(const std::string &name);
std::vector<std::string> influence_names();

// ---- one node's family ----

// a bond as the per-node sums see it
struct LpsBond {
  double r0;           // reference length |xi|
  double extension;    // e = |y_j - y_i| - |xi|
  double omega;        // influence function at r0
  double volume;       // V_j w_j: partner volume times partial-volume factor
};

// m_i = sum_j omega |xi|^2 V_j w_j (peri/lps computes it once, from the intact family
// when the bonds are made, and keeps it when bonds break)
inline double lps_weighted_volume_term(double omega, double r0, double volume)
{
  return omega * r0 * r0 * volume;
}
double lps_weighted_volume(const LpsBond *bonds, int nbond);

// sum_j omega |xi| e V_j w_j over the intact bonds: theta_i times m_i / d
inline double lps_dilatation_term(double omega, double r0, double extension, double volume)
{
  return omega * r0 * extension * volume;
}
// theta_i = (d / m_i) * sum; 0 for a node without a family (m_i = 0), as peri/lps
inline double lps_dilatation_from_sum(const LpsModuli &moduli, double weighted_volume, double sum)
{
  return weighted_volume != 0.0 ? moduli.dimension * sum / weighted_volume : 0.0;
}
double lps_dilatation(const LpsModuli &moduli, const LpsBond *bonds, int nbond,
                      double weighted_volume);

// ---- isotropy correction for cubic grids (PDFRAC's, not in peri/lps) ----

// On a square or simple-cubic grid the family's fourth moment sum_j omega |xi|^2 V_j w_j
// n^4 is not isotropic, so with theta and m exact the deviatoric energy is off by a few
// percent in shear and the opposite in uniaxial strain (3D, m = 3, peri/lps's partial
// volumes: +5.9 % and -4.2 %). Multiplying each bond's omega by 1 + c q(n), with the cubic
// harmonic q(n) = sum_k n_k^4 - 3/(d+2) of the bond's reference direction in the grid's
// axes, keeps the second moment isotropic and makes the fourth isotropic when
//   c = - sum_j W_j q_j / sum_j W_j q_j^2,  W_j = omega |xi|^2 V_j w_j
// (both sums over the node's family). For a bond, use the mean of its two ends' c, so
// that omega_ij = omega_ji and the forces stay the gradient of the energy.
inline double lps_cubic_harmonic(int dimension, double nx, double ny, double nz)
{
  return nx * nx * nx * nx + ny * ny * ny * ny + nz * nz * nz * nz - 3.0 / (dimension + 2.0);
}
// sum_wq = sum_j W_j q_j, sum_wqq = sum_j W_j q_j^2; 0 if the family has no anisotropy
inline double lps_isotropy_coefficient(double sum_wq, double sum_wqq)
{
  return sum_wqq > 0.0 ? -sum_wq / sum_wqq : 0.0;
}
inline double lps_isotropy_weight(double coefficient, double harmonic)
{
  return 1.0 + coefficient * harmonic;
}

// ---- one bond ----

// the scalar force state of node i on bond ij, t_ij (force per V_i V_j w_ij)
inline double lps_force_state(const LpsModuli &moduli, double theta_i, double weighted_volume_i,
                              double omega, double r0, double extension)
{
  if (weighted_volume_i == 0.0) return 0.0;
  return omega / weighted_volume_i *
         (lps_dilatation_coefficient(moduli) * theta_i * r0 +
          lps_deviatoric_coefficient(moduli) * extension);
}

// t_ij + t_ji, what acts along the deformed bond: node i receives
//   V_i V_j w_ij (t_ij + t_ji) (y_j - y_i)/|y_j - y_i|  and node j the opposite
// (positive: tension pulls the nodes together). omega depends on |xi| only, so
// omega_ij = omega_ji. 0 if either node has no family (peri/lps's test m_i, m_j > 0).
inline double lps_bond_force(const LpsModuli &moduli, double theta_i, double theta_j,
                             double weighted_volume_i, double weighted_volume_j, double omega,
                             double r0, double extension)
{
  if (!(weighted_volume_i > 0.0 && weighted_volume_j > 0.0)) return 0.0;
  return lps_force_state(moduli, theta_i, weighted_volume_i, omega, r0, extension) +
         lps_force_state(moduli, theta_j, weighted_volume_j, omega, r0, extension);
}

// e^d = e - theta |xi| / d (theta of the node whose energy it is)
inline double lps_deviatoric_extension(const LpsModuli &moduli, double theta, double r0,
                                       double extension)
{
  return extension - theta * r0 / moduli.dimension;
}

// ---- energy density ----

// kappa theta^2 / 2, the volumetric part of W_i
double lps_dilatation_energy(const LpsModuli &moduli, double theta);
// one bond's share of the deviatoric part: (B / (2 m_i)) omega (e^d)^2 V_j w_j
double lps_deviatoric_energy_term(const LpsModuli &moduli, double weighted_volume, double theta,
                                  double omega, double r0, double extension, double volume);
// W_i of a node (energy per unit volume; the node's energy is V_i W_i)
double lps_energy_density(const LpsModuli &moduli, const LpsBond *bonds, int nbond,
                          double weighted_volume, double theta);

// ---- continuum values of a full horizon ----

// m of a full horizon: 3D 4 pi int_0^delta omega xi^4 dxi, 2D 2 pi h int_0^delta omega xi^3 dxi
// (h the thickness, in 2D node volumes are area * h; ignored in 3D). Closed forms:
// unit 4 pi delta^5/5 (3D), pi h delta^4/2 (2D); inverse pi delta^4, 2 pi h delta^3/3.
double lps_weighted_volume_continuum(Model model, const Influence &influence, double delta,
                                     double thickness);

// what the surface correction raises a cut family to: under a uniaxial stretch s along
// any axis, a full horizon has theta = s and W = (kappa/2 + G (d-1)/d) s^2
struct LpsContinuumProbe {
  double dilatation_per_stretch;    // theta / s = 1
  double energy_per_stretch2;       // W / s^2
};
LpsContinuumProbe lps_continuum_probe(const LpsModuli &moduli);

// ---- critical stretch from the fracture energy G0 ----

// G0 = (pairwise G + dilatation (kappa - (d+2) G / d)) s0^2 delta, written so because W
// splits into a bond-by-bond part and a part in theta only:
//   W = (kappa - (d+2) G / d) theta^2 / 2 + (d(d+2) G / (2 m)) sum_j omega e^2 V_j w_j
// (the cross term of e^d cancels by the definition of theta)
struct LpsFractureCoefficients {
  double pairwise;      // times G
  double dilatation;    // times (kappa - (d+2) G / d): zero at the bond-based Poisson ratio
};

enum class LpsFractureRule {
  // Madenci & Oterkus 2014 (Peridynamic Theory and Its Applications, Springer), derived
  // with omega = delta/|xi| (any multiple of 1/|xi|; other influence functions get the
  // same closed form): 3D 3G + (3/4)^4 (K - 5G/3), 2D 6G/pi + 16/(9 pi^2) (kappa - 2G)
  MadenciOterkus,
  // the energy stored across a plane when every bond crossing it is at s0 and the others
  // unstretched, the nodes' theta included: the same pairwise term, and the dilatation
  // term integral_{-delta}^{delta} theta(z)^2 / 2 dz of that state (3D, omega = 1/|xi|:
  // 26/45); computed by quadrature for any influence function
  SeparatedState
};

LpsFractureCoefficients lps_fracture_coefficients(LpsFractureRule rule, Model model,
                                                  const Influence &influence);
double lps_critical_stretch(LpsFractureRule rule, const LpsModuli &moduli,
                            const Influence &influence, double g0, double delta);
// the inverse
double lps_fracture_energy(LpsFractureRule rule, const LpsModuli &moduli,
                           const Influence &influence, double s0, double delta);

// theta(z) / s0 of the separated state at depth z below the plane (z in [0, delta]):
// d m_cross(z) / m, m_cross the part of m of the bonds that cross the plane
double lps_crossing_dilatation(Model model, const Influence &influence, double z, double delta);

// ---- peri/lps's dilatation (compat lps) ----

// theta_i = (3 / m_i) sum, as LAMMPS's peri/lps groups it (0 if m_i = 0); the rest of
// compat lps's arithmetic is the loop's (core/lps_loop.h), checked against peri/lps itself
inline double lps_dilatation_peri_order(double sum, double weighted_volume)
{
  return weighted_volume != 0.0 ? (3.0 / weighted_volume) * sum : 0.0;
}

}    // namespace pdfrac

#endif
