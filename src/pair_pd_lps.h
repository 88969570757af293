/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: pair_style pd/lps, the linear peridynamic solid (Silling et al. 2007): the
   ordinary state-based model of an isotropic solid of any Poisson ratio, 3D and 2D
   (plane stress, plane strain), with critical-stretch bond breaking. A leaf of PairPD; the
   physics is core/lps.h.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pd/lps,PairPDLPS);
// clang-format on
#else

#ifndef LMP_PAIR_PD_LPS_H
#define LMP_PAIR_PD_LPS_H

#include "core/lps.h"
#include "core/lps_loop.h"
#include "pair_pd.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairPDLPS : public PairPD {
 public:
  PairPDLPS(class LAMMPS *);
  ~PairPDLPS() override;

  void compute(int, int) override;
  void setup() override;
  void coeff(int, char **) override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // PDBondModel
  bool make_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                 double &weight) const override;
  double bond_stiffness(int itype, int jtype, int kind) const override;
  double bulk_stiffness(int itype) const override;
  bool bond_based() const override { return false; }
  bool keeps_family_sum() const override { return true; }
  double family_sum_term(int itype, int jtype, double r0, double weight,
                         double r0_stored) const override;
  // compat lps: peri/lps's reference positions and order (bonds break after their force)
  bool keeps_atom_x0() const override { return compat_lps; }
  bool breaks_before_force() const override { return !compat_lps; }
  // PDEnergyModel
  double elastic_energy() override;

 protected:
  const pdfrac::Influence *influence;
  pdfrac::LpsFractureRule fracture_rule;
  // per type pair: the moduli of the model's dimension, the critical stretch, and the
  // micromodulus of the bond-based solid with the same P-wave modulus (the stable time
  // step's estimate and the contact laws' scale)
  std::vector<pdfrac::LpsModuli> moduli;    // (ntypes + 1)^2
  double **poisson, **s00, **c_equivalent;
  // compat lps: peri/lps's node critical stretch s0 = s00 - alpha s_min (Parks et al. 2008),
  // its short-range force from 18 K / (pi delta^4), and the moduli of each end's own type
  bool compat_lps;
  double **alpha, **contact_pmb_c0;
  bool contact_same_density() const override { return compat_lps; }
  int ntypes_plus_one;
  const pdfrac::LpsModuli &moduli_of(int itype, int jtype) const
  {
    return moduli[(size_t) itype * ntypes_plus_one + jtype];
  }
  std::vector<std::string> setting_keywords() const override;
  void reset_settings() override;
  int parse_setting(const std::string &key, int iarg, int narg, char **arg) override;
  void check_settings() override;
  void add_stable_bound_inputs(std::vector<double> &in) const override;
  std::vector<double> build_settings() const override;

  // per node: the dilatation (local and ghost), theta / m and 1 / m
  double *theta;
  int nmax_theta;
  std::vector<double> node_u, node_v;
  void grow_node_arrays();
  void allocate();
  void mix(int i, int j);
  double equivalent_micromodulus(const pdfrac::LpsModuli &m, double g0, double delta) const;
  void check_compat_lps();
  void init_model() override;

  // the loops' constants per entry of the family's geometry table (2 x entry + no-fail)
  std::vector<pdfrac::LpsBondCoef> coefs;
  int coef_version;
  pdfrac::LpsBondCoef bond_coef(int itype, int jtype, double r0, double weight,
                                bool nofail) const;
  void update_bond_coefficients();
  struct DirectGeometry;
  template <class Base> struct PeriImageGeometry;
  double build_prd[3];
  int coef_box_version;
  bool box_changed_since_build();

  // one step: the dilatation of every node, then the bond forces (core/lps_loop.h)
  std::vector<double> bond_length;    // per stored bond, this step; -1: broken
  std::vector<std::pair<int, int>> broken_now;
  std::vector<double> neg_s0_next, smin_next;    // compat lps: the next node state
  template <class Geometry> void run_loops(LoopOutput &out, const Geometry &geometry);
  template <class Geometry> void dilatation_loop(const Geometry &geometry);
  void finish_dilatation();
  template <class Geometry>
  void force_loop(const Geometry &geometry, pdfrac::LpsLoopOutput &lout, bool evflag_now);
  template <pdfrac::LpsBreakOrder ORDER, pdfrac::LpsPeriTracking PERI, class Geometry>
  void force_loop_as(const Geometry &geometry, pdfrac::LpsLoopOutput &lout, bool evflag_now,
                     const pdfrac::LpsPeriBreaking *peri);
  bool after_fresh = false;    // compat lps: the last step was the one after the build
  pdfrac::LpsPeriTracking peri_tracking() const;
  void uniform_node_s0();
  void begin_peri_breaking(pdfrac::LpsPeriBreaking &peri);
  void end_peri_breaking();
  void remove_broken_bonds();
  void tally_dilatation_energy(pdfrac::LpsLoopOutput &lout) const;
  template <class Visit> void with_geometry(Visit visit);
  struct StepVisit;
  struct EnergyVisit;
  template <class Geometry> void energy_loops(const Geometry &geometry, double *w, double *fscratch);
  pdfrac::LpsLoopInput<tagint> loop_input() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
