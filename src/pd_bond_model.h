/* PDFRAC: the interfaces between a PD pair style and the rest of the package: what the
   bond-family fix needs to build and store families (PDBondModel), how it scales bonds at
   the build (PDBondScaling), and what the energy ledger reads (PDEnergyModel). A pair style
   that owns bonds implements them; the fix holds no physics. */
#ifndef PDFRAC_PD_BOND_MODEL_H
#define PDFRAC_PD_BOND_MODEL_H

#include "core/lamina.h"

namespace pdfrac {

struct LaminaFitReport;
struct LaminaTarget;

// what the bond families' storage needs of a PD pair style: which pairs are bonds, with
// what weight, their stiffness and length scales, and the stable time step. The computes
// and fixes of the package use only this and the two interfaces below, never the style.
class PDBondModel {
 protected:
  // not deleted through this interface: a non-virtual destructor carries no exception
  // specification to clash with that of LAMMPS's Pointers (noexcept(false) since 2023)
  ~PDBondModel() = default;

 public:
  // largest reference bond length of any family (for the box-size check)
  virtual double max_bond_length() const = 0;
  // the horizon of the type pair as set now (pair_coeff), to tell families built with
  // another one
  virtual double horizon(int itype, int jtype) const = 0;
  // the node spacing implied by a node volume (2D: the area over the thickness)
  virtual double node_spacing(double volume) const = 0;
  // the thickness of a 2D body (1 in 3D)
  virtual double body_thickness() const = 0;

  // is the pair (itype, jtype) with reference bond vector xi (length r0) a bond, and with
  // what weight (partial-volume fraction times kernel shape)? vi, vj: node volumes
  virtual bool make_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                         double &weight) const = 0;

  // graded node sets (pd/graded): each node's own horizon, local and ghost nodes (nullptr: the
  // horizons of the type pairs). Then make_graded_bond decides which pairs are bonds, from
  // the two nodes' horizons by the model's rule, and the weight holds the bond's
  // micromodulus relative to bond_stiffness at the type pair's horizon
  virtual const double *node_horizons() const { return nullptr; }
  virtual bool make_graded_bond(int itype, int jtype, const double *xi, double r0, double vi,
                                double vj, double /*hi*/, double /*hj*/, double &weight) const
  {
    return make_bond(itype, jtype, xi, r0, vi, vj, weight);
  }
  // graded sets: the largest distance at which nodes of these horizons and spacings may
  // share a bond or be counted in each other's family volume; it must not decrease when
  // the second node's horizon or spacing grows (core/graded_search.h)
  virtual double graded_reach(double /*hi*/, double /*dxi*/, double /*hj*/, double /*dxj*/) const
  {
    return 0.0;
  }
  // graded sets: the horizon with which a bond between nodes of horizons hi, hj breaks
  virtual double graded_break_horizon(double hi, double /*hj*/) const { return hi; }
  // zero the third moment of every node whose family no free surface cuts (the patch test
  // of a linear displacement across a change of resolution, core/horizon_rule.h)
  virtual bool corrects_patch_test() const { return false; }

  // what a bond is: a matrix bond (every pair in the horizon), or a fiber bond of a lamina
  // (Hu 2012 ch. 4), in addition to the matrix bond between the same nodes
  enum BondKind { BOND_MATRIX = 0, BOND_FIBER = 1 };

  // does a bond carry f = c w s e (bond-based; the computes that evaluate bonds outside the
  // pair, pd/energy/atom and pd/jintegral, need it), or a state-based force
  virtual bool bond_based() const { return true; }

  // micromodulus scale of a bond of the kind between the types (kernel shape in the weight)
  virtual double bond_stiffness(int itype, int jtype, int kind) const = 0;
  // continuum integral of c(xi) |xi| over a full horizon of a node of this type
  virtual double bulk_stiffness(int itype) const = 0;
  // scale bonds near free surfaces to the bulk stiffness when the families are built
  virtual bool surface_correction() const = 0;

  // Silling-Askari stable time step of the families (intact bonds only, or all)
  virtual double stable_timestep(bool intact_only) = 0;
  // the sharp bound 2 / omega_max of the linearised bond forces (core/spectral_bound.h)
  virtual double sharp_timestep() = 0;

  // how bond geometries are stored: a shared table when they fit (AUTO), always per bond,
  // or a table or an error
  enum Storage { STORAGE_AUTO = 0, STORAGE_TABLE = 1, STORAGE_BOND = 2 };
  virtual int geometry_storage() const { return STORAGE_AUTO; }

  // a state-based model's per-node sum over the family as built, kept when bonds break
  // (e.g. the weighted volume m_i = sum_j omega |xi|^2 w V_j of the linear peridynamic
  // solid): the family fix sums family_sum_term(...) V_j over each node's bonds at the build
  // and carries the sums with the atoms (FixPDFamily::family_sum0)
  virtual bool keeps_family_sum() const { return false; }
  // r0_stored: the distance of the two nodes' stored reference positions x0 without the
  // periodic image (what peri/lps's weighted volume uses); r0 otherwise
  virtual double family_sum_term(int /*itype*/, int /*jtype*/, double /*r0*/, double /*weight*/,
                                 double /*r0_stored*/) const
  {
    return 0.0;
  }

  // keep atom_style peri's x0 as LAMMPS set it (creation or data file), as peri/pmb does,
  // instead of taking the positions at the family build as the reference
  virtual bool keeps_atom_x0() const { return false; }
};

// how the family build scales bonds (the surface correction, a lamina's fiber bonds and
// its fit to Qbar): the defaults are a model without fibers that scales nothing
class PDBondScaling {
 protected:
  ~PDBondScaling() = default;

 public:
  using BondKind = PDBondModel::BondKind;
  // fiber bonds: does the model have any, per-node data for the decisions (called before
  // the families are scanned), and is the pair (local indices i, j) a fiber bond and with
  // what weight
  virtual bool has_fiber_bonds() const { return false; }
  virtual void prepare_bonds() {}
  virtual bool make_fiber_bond(int, int, const double *, double, double &) const { return false; }

  // stiffness scaling when the families are built. For each kind the model asks for, the
  // fix sums per node S_i = sum_j bond_stiffness * weight * r0 * bond_alignment * V_j over
  // the node's bonds of the kind, and the largest S of each scaling class (nodes that
  // share a bulk value, e.g. a type), then scales each bond by the mean of
  // family_scale(node, kind, S_node, S_max of its class) of its two nodes
  virtual bool scales_bonds(int) const { return false; }
  virtual int scale_classes() const { return 1; }
  virtual int scale_class(int) const { return 0; }    // in [0, scale_classes())
  virtual double bond_alignment(int, int, int, const double *) const { return 1.0; }
  virtual double family_scale(int, int, double, double) { return 1.0; }
  // weight the matrix bonds of the node's type by 1 + beta h so that its bulk family is
  // isotropic on a grid: beta = -sum w_m g / sum w_m g h over the fullest families of its
  // class, with each bond's terms below (reference vector d, its length r, r0 and weight);
  // the default is the bond-based lamina's, w_m = weight r0, g the cubic moment and
  // h = cos 4 theta of the 2D bond (core/lamina.h)
  virtual bool corrects_grid_anisotropy(int /*itype*/) const { return false; }
  struct AnisotropyTerms {
    double moment_weight, g, h;
  };
  virtual AnisotropyTerms anisotropy_terms(int /*itype*/, int /*jtype*/, const double *d, double r,
                                           double r0, double weight) const
  {
    return {weight * r0, pdfrac::cubic_moment(d[0], d[1], r), pdfrac::cos_4theta(d[0], d[1], r)};
  }
  // lamina nodes (local or ghost): what the node's class must be (core/lamina_fit.h)
  using LaminaTarget = pdfrac::LaminaTarget;
  virtual bool lamina_target(int /*i*/, LaminaTarget &) const { return false; }
  // what the scaled bulk families of a class have, once after each build
  virtual void report_lamina(int /*cls*/, const LaminaFitReport &) {}
  // is the type a lamina (fix pd/fiber's angle acts on its nodes)
  virtual bool is_lamina(int /*itype*/) const { return false; }
};

// the energy ledger's view of a PD pair style (compute pd/energy/ledger, fix PD_LEDGER)
class PDEnergyModel {
 protected:
  ~PDEnergyModel() = default;

 public:
  // in energy units (force x distance), sums over this rank's nodes and bonds only (the
  // caller reduces): the elastic energy of the intact bonds at the current positions, the
  // energy of the contact pairs, and the energy the bonds held at the step they broke,
  // since the families were built
  virtual double elastic_energy() = 0;
  // a model whose energy is not a sum over bonds (state-based): the strain energy density
  // W_i of every local node at the current positions, over its intact bonds, into w (atom->nmax
  // entries; the ghosts' entries are scratch); false if the model has none to give
  virtual bool node_energy_density(double * /*w*/) { return false; }
  virtual double contact_energy() = 0;
  virtual double broken_bond_energy() const = 0;
  // a run that went unstable: an ERROR (true, the default) or a WARNING
  virtual bool unstable_is_error() const { return true; }
  // the ledger books the half kick a breaking bond's force misses (it breaks before its force,
  // the default) or gets once too often (peri/pmb's order: its last force acts in the next
  // step's first half kick). When tracked, broken_forces() holds after each compute the force
  // densities the bonds that broke in it had then, 3 per owned node with the ghosts' shares
  // summed in, or nullptr when no bond broke (the same on every rank)
  virtual void track_broken_forces(bool) {}
  virtual const double *broken_forces() const { return nullptr; }
  virtual bool breaks_before_force() const { return true; }
};

}    // namespace pdfrac

#endif
