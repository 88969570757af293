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

#include "core/contact_law.h"
#include "core/contact_search.h"
#include "core/damage_law.h"
#include "core/kernel.h"
#include "core/lamina.h"
#include "core/lamina_fit.h"
#include "core/material.h"
#include "core/partial_volume.h"
#include "pair.h"
#include "pd_bond_model.h"

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class PairPDBond : public Pair, public pdfrac::PDBondModel {
 public:
  PairPDBond(class LAMMPS *);
  ~PairPDBond() override;

  void compute(int, int) override;
  void setup() override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // PDBondModel
  double max_bond_length() const override { return cut_global; }
  bool make_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                 double &weight) const override;
  double bond_stiffness(int itype, int jtype, int kind) const override;
  double bulk_stiffness(int itype) const override;
  bool surface_correction() const override { return surface; }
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
  int geometry_storage() const override { return storage; }
  bool keeps_atom_x0() const override { return compat_pmb; }

  double horizon(int itype, int jtype) const override
  {
    return delta[MIN(itype, jtype)][MAX(itype, jtype)];
  }
  double node_spacing(double volume) const override;
  double body_thickness() const override { return thickness; }
  double elastic_energy() override;
  double contact_energy() override;
  double broken_bond_energy() const override { return energy_broken; }
  bool unstable_is_error() const override { return !unstable_warn; }
  void track_broken_forces(bool on) override { track_broken = on; }
  const double *broken_forces() const override
  {
    return track_broken && broke_now ? broken_f.data() : nullptr;
  }
  bool breaks_before_force() const override { return !compat_pmb; }

  // is the type a lamina (pair_coeff I I lamina ...)
  bool is_lamina(int itype) const override
  {
    return itype > 0 && itype < (int) lamina.size() && lamina[itype].on;
  }

  // Silling-Askari bound min_i sqrt(2 rho_i / sum_j V_j c_ij w_ij / |xi_ij|), over intact
  // bonds only or over all bonds of the reference families
  double stable_timestep(bool intact_only) override;

 protected:
  pdfrac::Model model;
  const pdfrac::Kernel *kernel;
  pdfrac::VolumeRule volume_rule;
  double thickness;
  bool compat_pmb;
  bool model_set, volume_set, thickness_set, contact_set;
  // contact: CONTACT_NONE, or 1 + the law's place in core/contact_law.cpp's table (restart
  // files store it: 1 is pmb, as before there were other laws); contact_law: the law and its
  // coefficients
  enum { CONTACT_NONE = 0 };
  int contact;
  pdfrac::ContactChoice contact_law{nullptr, {0.0, 0.0}};
  void set_contact_law(const pdfrac::ContactLaw *law);
  void write_contact_restart(FILE *fp);
  void read_contact_restart(FILE *fp);
  double contact_radius(double vi, double vj) const;
  double contact_cut;    // largest contact distance (1.35 x node spacing, as peri/pmb)
  double dt_stable;
  bool surface;                        // energy-based surface correction at build time
  int storage;                         // PDBondModel::Storage
  // the damage law (core/damage_law.h) and its values, as the damage keyword set them
  const pdfrac::DamageLaw *damage_law;
  double damage_values[pdfrac::kMaxDamageParams];
  // the law the bond loop runs this step: damage_law, or Silling's if its values make it
  // that, or with compat pmb the variant of peri/pmb's law the step needs (begin_step)
  const pdfrac::DamageLaw *step_law;
  bool unstable_warn;                  // a run gone unstable: WARNING instead of ERROR
  bool families_were_built;            // fix PD_FAMILY held built families (unfix is an error)
  std::vector<double> bound_inputs;    // what the stable time step was computed from
  std::vector<double> stable_bound_inputs();
  void gather_broken_forces(bool any_broke);
  std::vector<std::vector<double>> broken_events_thread;    // threaded variant: per thread
  double energy_broken;                 // energy the bonds held when they broke (this rank)
  bool track_broken, broke_now;         // the ledger's broken-bond forces (broken_forces())
  std::vector<double> broken_f;         // 3 per node (local + ghost)
  std::vector<double> broken_events;    // i, j, f_i, f_j of each bond that broke (serial)
  bool reverse_broken;                  // pack_reverse_comm sends broken_f

  // per type pair
  double **c0, **s00, **alpha, **delta;
  double **youngs, **g0;         // engineering inputs, 0 for raw pair_coeff (for mixing)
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
  double cut_global;     // largest family cutoff of any type pair
  double max_spacing;    // largest node spacing (from node volumes), for the cutoffs

  class FixPDFamily *family;
  double *s0_new;         // peri/pmb mode: next step's critical stretch of each node
  double *stiffness;      // sum_j V_j c w / |xi| per node, for the stable time step
  double *node_damage;    // damage-raised s0: damage of each node at the previous step
  double *intact_now;     // and this step's intact family volume
  int nmax, nmax_stiffness, nmax_damage;

 public:
  // what the bond loop needs of a bond besides its end nodes: one entry per distinct
  // geometry of the family's table, rebuilt when the geometry or the coefficients change
  struct BondCoef {
    double inv_r0, coef, coef_v, s0, alpha, r0, weight;    // coef = c w, coef_v = c w V
    bool nofail;
    unsigned char kind;    // BOND_MATRIX or BOND_FIBER
  };
  // where one bond loop (a thread's share, or all of it) puts its results
  struct LoopOutput {
    double **f;
    double *eatom;
    double **vatom;
    double *s0next;     // compat pmb: running max of the next critical stretch
    double *intact;     // damage law: intact family volume
    double *partner;    // rows of four per node: the partners' sums (see scatter_chunk)
    double eng, virial[6];
    double eng_broken;    // energy of the bonds that broke, V_i V_j c w s^2 r0 / 2
    // with the ledger's tracking: i, j, f_i (3), f_j (3) of each bond that broke
    std::vector<double> *broken_events = nullptr;
    bigint nbreak;
    tagint nonfinite;    // ID of a node with a non-finite force (0: none)
    // a thread's share may be part of each row: its bonds [first_of[i], end_of[i])
    // (nullptr: from 0, to nbond[i])
    const int *first_of = nullptr, *end_of = nullptr;
    // the partner rows this share writes: [rows_first, rows_last), -1: all local and ghost
    // nodes; zeroed first and folded into f at the end
    int rows_first = 0, rows_last = -1;
    // the rows visited: [ifrom, ito) of this list (nullptr: the nodes ifrom...ito - 1)
    const int *rows = nullptr;
    // bonds that broke (node, bond), removed later, when rows are shared by threads
    std::vector<std::pair<int, int>> *broken_later = nullptr;
  };
  // a contact candidate pair found at reneighbouring: nodes and contact distance
  struct ContactPair {
    int i, j;
    double d;
  };

 protected:
  std::vector<BondCoef> coefs;
  int coef_version;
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
  // all nodes have the same volume: it goes into the coefficients (uniform_v)
  bool uniform_volume;
  double uniform_v;
  bool kernel_logged;    // which instruction set the bond kernel runs with, said once
  std::vector<ContactPair> contact_pairs;    // closer than d + slack_i + slack_j: every step
  pdfrac::ContactSearch contact_search;
  std::vector<pdfrac::CandidatePair> contact_candidates;
  std::vector<double> contact_xref;        // each node's reference position
  std::vector<double> contact_slack_of;    // its slack from there
  std::vector<bigint> contact_ref_step;    // and the step it was set
  std::vector<int> contact_moved;          // nodes out of their slack this step
  std::vector<char> contact_is_moved;
  // the ghosts counted every step: not those that are periodic images of a local node (they
  // move with it while the box is fixed, and get its slack and reference with it)
  std::vector<int> contact_counted_ghosts;
  // no fix changes the box: periodic images follow their nodes, contact distances stay
  bool contact_box_fixed;
  double contact_counted_ghosts_count;    // for extract()

  void allocate();
  void mix(int i, int j);
  void grow_damage_arrays();
  void update_node_damage();
  void recount_node_damage();
  void finish_node_damage();
  void check_model_fits_dimension();
  int parse_setting(const std::string &key, int iarg, int narg, char **arg);
  int parse_damage(int iarg, int narg, char **arg);
  const pdfrac::DamageLaw *plain_damage_law() const;
  void write_damage_law(FILE *fp);
  void read_damage_law(FILE *fp);
  void check_fiber_bonds_have_a_lamina();
  void update_bond_coefficients();

  // one step, split so that a threaded variant reuses all but the loops
  void begin_step(bool contact_scan = true);
  void end_step(const LoopOutput &total);
  LoopOutput serial_output();
  // the rows of LoopOutput::partner, 32-byte aligned, one set per thread (slot); grown by
  // begin_step for one slot, and for nslots before a parallel region (never inside it)
  void grow_partner_rows(int nslots);
  double *partner_rows(int slot);
  std::vector<std::vector<double>> partner_store;
  std::vector<int> no_bonds_before;    // zeros: where whole rows start
  void bond_loop(int ifrom, int ito, LoopOutput &out);
  void contact_loop(int kfrom, int kto, LoopOutput &out);
  bool update_contact_pairs(bool scan);
  int count_contact_moved(int kfrom, int kto) const;
  int count_contact_moved_ghosts() const;
  void refresh_contact_pairs();
  void find_contact_pairs();
  void add_contact_pairs();
  double contact_distance(int i, int j) const;
  bool contact_found_now;    // all candidates were found this step
  double contact_slack() const;
  double contact_slack_max() const;

  // maps the registered law to its loop (pdfrac::with_damage_law)
  struct LawLoop;
  template <class Law> void bond_loop_law(int ifrom, int ito, LoopOutput &out);
  template <class Law, class Geometry>
  void bond_loop_geometry(int ifrom, int ito, LoopOutput &out, const Geometry &geometry);
  template <int DIM, class Law, class Geometry, int EVFLAG, int UNIFORM>
  void eval(int ifrom, int ito, LoopOutput &out, const Geometry &geometry);
  template <class Law, int EVFLAG>
  void contact_eval(int kfrom, int kto, LoopOutput &out, const Law &law);
};

}    // namespace LAMMPS_NS

#endif
#endif
