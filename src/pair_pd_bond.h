/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: pair_style pd/bond, bond-based peridynamics with critical-stretch breaking
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pd/bond,PairPDBond);
// clang-format on
#else

#ifndef LMP_PAIR_PD_BOND_H
#define LMP_PAIR_PD_BOND_H

#include "core/kernel.h"
#include "core/lamina.h"
#include "core/lamina_fit.h"
#include "core/lattice_stencil.h"
#include "pair_pd.h"

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

// the bond-based leaf of PairPD: f = c w s e with critical-stretch breaking, engineering or
// raw coefficients, lamina types, and peri/pmb's compatibility mode
class PairPDBond : public PairPD {
 public:
  PairPDBond(class LAMMPS *);
  ~PairPDBond() override;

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
  bool make_graded_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                        double hi, double hj, double &weight) const override;
  double bond_stiffness(int itype, int jtype, int kind) const override;
  double bulk_stiffness(int itype) const override;
  bool has_fiber_bonds() const override;
  void prepare_bonds() override;
  bool make_fiber_bond(int i, int j, const double *xi, double r0, double &weight) const override;
  bool scales_bonds(int kind) const override;
  int scale_classes() const override;
  int scale_class(int i) const override;
  double bond_alignment(int i, int j, int kind, const double *xi) const override;
  double family_scale(int i, int kind, double sum, double class_max) override;
  bool corrects_grid_anisotropy(int itype) const override
  {
    return is_lamina(itype) && !lamina[itype].fit_moments;
  }
  bool lamina_target(int i, LaminaTarget &t) const override;
  void report_lamina(int cls, const pdfrac::LaminaFitReport &r) override;
  bool keeps_atom_x0() const override { return compat_pmb; }

  double elastic_energy() override;
  bool breaks_before_force() const override { return !compat_pmb; }

  // stencil yes: the bonds of this processor's rows that the stencils hold now
  double stencil_bonds() const
  {
    double n = 0.0;
    for (const auto &s : stencils) n += (double) s.bonds();
    return n;
  }

  // is the type a lamina (pair_coeff I I lamina ...)
  bool is_lamina(int itype) const override
  {
    return itype > 0 && itype < (int) lamina.size() && lamina[itype].on;
  }

 protected:
  const pdfrac::Kernel *kernel;
  bool compat_pmb;
  bool use_stencil;    // the 'stencil yes' keyword: lattice bonds in the stencil loop
  // can the style run the stencil (the threaded variant cannot)
  virtual bool stencil_supported() const { return true; }
  // the keywords pd/bond adds (kernel, compat) and its checks
  std::vector<std::string> setting_keywords() const override;
  void reset_settings() override;
  int parse_setting(const std::string &key, int iarg, int narg, char **arg) override;
  void check_settings() override;
  std::vector<double> build_settings() const override;
  void init_model() override;
  void add_stable_bound_inputs(std::vector<double> &in) const override;
  bool contact_same_density() const override { return compat_pmb; }
  std::string graded_unsupported() const override;
  int pack_reverse_own(int, int, double *) override;
  void unpack_reverse_own(int, int *, double *) override;

  // per type pair (delta, youngs and g0: PairPD)
  double **c0, **s00, **alpha;
  double **cfiber, **s0fiber;    // fiber bonds (lamina types, same type only; 0: none)

  // lamina types (Hu, Ha & Bobaru 2012; pair_coeff I I lamina ...)
  struct Lamina {
    bool on;
    bool fit_moments;    // scaling moments (fitted to Qbar), else the seed's factors
    double e11, e22, gm, gf, angle, band;    // angle in degrees
    const pdfrac::Kernel *kernel;
    pdfrac::LaminaConstants constants;
  };
  std::vector<Lamina> lamina;                         // per type, [0] unused
  std::vector<const pdfrac::Kernel *> pair_kernel;    // per type pair; nullptr: the style's
  bool any_lamina;
  // at the family build: each node's scaling class (type, and the pd/fiber fix that set
  // its fiber angle) and fiber direction
  std::vector<int> node_class;
  std::vector<double> node_cos, node_sin;
  std::vector<double> fiber_angles;     // angle (degrees) of each pd/fiber fix, in order
  std::vector<double> bulk_scale[2];    // per class and kind: the bulk factor applied
  bool lamina_logged;
  const pdfrac::Kernel &kernel_of(int itype, int jtype) const;
  double pair_weight(const pdfrac::Kernel &k, const double *xi, double r0, double horizon,
                     double dx) const;
  double lamina_family_target(int itype, int kind) const;
  void coeff_lamina(int narg, char **arg, int ilo, int ihi, int jlo, int jhi);
  void set_lamina_constants(int itype);
  void parse_lamina_keywords(int narg, char **arg, Lamina &l, double &nu12_asked,
                             double &g12_asked);
  void log_lamina_constants(const char *type_arg, const Lamina &l, double nu12_asked,
                            double g12_asked);
  void log_lamina_scaling();
  void log_lamina_report(int itype, double phi, const std::string &where, const Lamina &l,
                         const pdfrac::LaminaFitReport &r);
  std::vector<pdfrac::LaminaFitReport> lamina_reports;    // per class, from the last build
  double *s0_new;    // peri/pmb mode: next step's critical stretch of each node
  int nmax;

 public:
  // what the bond loop (core/bond_loop.h) reads of a bond besides its end nodes: one entry
  // per distinct geometry of the family's table, rebuilt when the geometry or the
  // coefficients change
  using BondCoef = pdfrac::BondCoef;

 protected:
  std::vector<BondCoef> coefs;
  int coef_version;
  bool graded_table;    // the table's entries hold the graded values (GradedTableGeometry)
  // compat pmb: is the node s0 bookkeeping needed this step (alpha != 0, or a bond broke)?
  bool pmb_tracking, all_alpha_zero, s0_track_next;
  // alpha = 0 and one s00 for all type pairs: once the node s0 come from the bonds, the
  // threshold of every intact bond is s00 (both its nodes have an intact bond)
  bool uniform_s00, s0_from_bonds, threshold_is_s00;
  // alpha > 0, one s00 and alpha for all type pairs: the loop tracks each node's smallest
  // stretch (PmbUniformCriticalStretch); track_min_stretch: it does this step
  bool uniform_pmb_alpha, track_min_stretch;
  // peri/pmb of LAMMPS 4 Jul 2026 on with type-dependent s00 or alpha: each bond's threshold
  // is s00_ij - alpha_ij max(smin_i, smin_j) (PDFRAC_PMB_PER_BOND_S0); the loop tracks the
  // smallest stretch of each node into atom->smin. The loop's filter uses the smallest s00
  // and the largest alpha of all type pairs
  bool pmb_per_bond;
  double pmb_s00_min, pmb_alpha_max;
  bool kernel_logged;    // which instruction set the bond kernel runs with, said once

  void allocate();
  // one pair_coeff line's values (youngs and g0 are 0 for raw coefficients)
  struct PairCoeff {
    double c0 = 0.0, s0 = 0.0, delta = 0.0, alpha = 0.0, youngs = 0.0, g0 = 0.0;
  };
  PairCoeff parse_raw_coeff(int narg, char **arg);
  PairCoeff parse_engineering_coeff(int narg, char **arg);
  void mix(int i, int j);
  void check_fiber_bonds_have_a_lamina();
  void update_bond_coefficients();

  // one step, split so that a threaded variant reuses all but the loops
  void begin_step(bool contact_scan = true);
  void end_step(const LoopOutput &total);
  // PairPD's, with compat pmb's running max of the next s0
  LoopOutput serial_output();
  void bond_loop(int ifrom, int ito, LoopOutput &out);

  // maps the registered law to its loop (pdfrac::with_damage_law)
  struct LawLoop;
  template <class Law> void bond_loop_law(int ifrom, int ito, LoopOutput &out);
  template <class Law, class Geometry>
  void bond_loop_graded(int ifrom, int ito, LoopOutput &out, const Geometry &geometry);
  template <class Law, class Geometry>
  void bond_loop_geometry(int ifrom, int ito, LoopOutput &out, const Geometry &geometry);
  // graded sets: what the bonds read of their partners, from each reneighbouring
  std::vector<pdfrac::BondPartner> graded_nodes;
  void refresh_graded_nodes();
  template <int DIM, class Law, class Geometry, int EVFLAG, int UNIFORM>
  void eval(int ifrom, int ito, LoopOutput &out, const Geometry &geometry);

  // 'stencil yes' (pair_pd_bond_stencil.cpp): the bonds between nodes of one lattice are the
  // stencil's, moved to the second part of their rows, [nfirst[i], nbond[i]) of the family;
  // the row loop runs the first parts. Steps the stencil cannot do (per-atom energy or
  // virial, the ledger's events) run all of every row.
  std::vector<pdfrac::LatticeStencil> stencils;    // one per lattice (node volume)
  std::vector<double> stencil_volumes;
  std::vector<double> stencil_xref;
  std::vector<unsigned char> stencil_candidate;
  // a lattice per volume of at least this many of a processor's nodes and this share
  static constexpr int kStencilMinNodes = 64, kStencilMaxLattices = 4;
  static constexpr double kStencilMinShare = 0.02;
  bool stencil_built, stencil_stale, stencil_log_pending, stencil_off_said;
  int stencil_partner_version, stencil_geometry_version, stencil_coef_version;
  int stencil_nlocal, stencil_nall;
  bool stencil_can_run() const;
  bool stencil_rows_valid() const;
  bool stencil_step(LoopOutput &out);
  void stencil_nodes(double volume, bool positions);
  void stencil_forget(int i, int j);
  void stencil_seen();
  void build_stencil();
  void refresh_stencil();
  void log_stencil();
  int *stencil_row_split();
};

}    // namespace LAMMPS_NS

#endif
#endif
