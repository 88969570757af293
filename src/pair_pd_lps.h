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
  bool node_energy_density(double *w) override;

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
  // isotropy cubic: each matrix bond's omega times 1 + c q(n) (core/lps.h), so that the bulk
  // family of a square or simple-cubic grid is isotropic to fourth order
  bool isotropy_cubic;
  bool corrects_grid_anisotropy(int) const override { return isotropy_cubic; }
  AnisotropyTerms anisotropy_terms(int itype, int jtype, const double *d, double r, double r0,
                                   double weight) const override;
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
  int m_sent_version = -1, m_sent_nall = -1;    // the ghosts' m as of these partners
  void grow_node_arrays();
  void allocate();
  void mix(int i, int j);
  double equivalent_micromodulus(const pdfrac::LpsModuli &m, double g0, double delta) const;
  void check_compat_lps();
  void init_model() override;

  // the loops' constants per entry of the family's geometry table (2 x entry + no-fail)
  std::vector<pdfrac::LpsBondCoef> coefs;
  int coef_version;
  pdfrac::LpsBondCoef bond_coef(int itype, int jtype, double r0, double weight, bool nofail) const;
  void update_bond_coefficients();

  // one step: the dilatation of every node, then the bond forces (core/lps_loop.h), on
  // rows [ifrom, ito) whose bonds are bond_length[k0...] (all rows, or a thread's share)
  struct RowShare {
    int ifrom, ito;
    std::size_t k0;
  };
  std::vector<double> bond_length;            // per stored bond, this step; -1: broken
  std::vector<std::size_t> row_first_bond;    // per row: its first bond in bond_length
  std::vector<std::pair<int, int>> broken_now;
  LoopOutput begin_step();
  void dilatation_rows(const RowShare &rows, double *sum, std::vector<std::pair<int, int>> &broken,
                       bool breaking);
  void finish_dilatation();
  pdfrac::LpsLoopOutput loop_output(double *eatom_out, double **vatom_out);
  void tally_dilatation_energy(pdfrac::LpsLoopOutput &lout) const;
  void force_rows(const RowShare &rows, pdfrac::LpsLoopOutput &lout, bool evflag_now,
                  pdfrac::LpsPeriTracking tracking, const pdfrac::LpsPeriBreaking *peri);
  void end_step(LoopOutput &out, const pdfrac::LpsLoopOutput &lout);
  void remove_broken_bonds();
  struct DilatationRows;
  struct ForceRows;

  // the geometry storage of this step: the table (or per bond), with peri/lps's omega of
  // the current periodic box (compat lps after the box changed)
  struct DirectGeometry;
  template <class Base> struct PeriImageGeometry;
  bool image_geometry = false;
  double build_prd[3];
  int coef_box_version;
  bool box_changed_since_build();
  void prepare_geometry();
  template <class Visit> void with_geometry(Visit visit);
  pdfrac::LpsLoopInput<tagint> loop_input() const;

  // compat lps: peri/lps's breaking after the force and its node state
  std::vector<double> neg_s0_next, smin_next;
  pdfrac::LpsPeriBreaking peri_state{};
  bool after_fresh = false;    // the last step was the one right after the build
  pdfrac::LpsPeriTracking begin_force_rows();
  void end_force_rows(pdfrac::LpsPeriTracking tracking);
  pdfrac::LpsPeriTracking peri_tracking() const;
  void uniform_node_s0();
  void begin_peri_breaking(pdfrac::LpsPeriBreaking &peri);
  void end_peri_breaking();
};

}    // namespace LAMMPS_NS

#endif
#endif
