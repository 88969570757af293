/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: the base of the package's peridynamic pair styles (not a style itself).
   It owns what every PD pair shares: the keywords of the discretisation (model, thickness,
   volume rule, surface correction, storage, damage law, contact, unstable), the per type
   pair horizon and engineering inputs and their mixing, the bond-family fix and the energy
   ledger's fix, the checks of the node set, contact, node damage for the damage laws, the
   broken-bond forces of the ledger, the Silling-Askari stable time step, extract and the
   pieces of restart files. A leaf (pair_style pd/bond) adds its material law, its
   coefficients and the loop over its bonds (core/bond_loop.h).
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_PD_H
#define LMP_PAIR_PD_H

#include "core/bond_loop.h"
#include "core/contact_law.h"
#include "core/contact_search.h"
#include "core/damage_law.h"
#include "core/horizon_rule.h"
#include "core/material.h"
#include "core/partial_volume.h"
#include "pair.h"
#include "pd_bond_model.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairPD : public Pair,
               public pdfrac::PDBondModel,
               public pdfrac::PDBondScaling,
               public pdfrac::PDEnergyModel {
 public:
  // style: the name the messages give (e.g. "pd/bond", also for its /omp variant)
  PairPD(class LAMMPS *, const char *style);
  ~PairPD() override;

  void settings(int, char **) override;
  void init_style() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // PDBondModel: what every PD pair answers alike
  double max_bond_length() const override { return cut_global; }
  bool surface_correction() const override { return surface; }
  int geometry_storage() const override { return storage; }
  double horizon(int itype, int jtype) const override
  {
    return delta[MIN(itype, jtype)][MAX(itype, jtype)];
  }
  double node_spacing(double volume) const override;
  double body_thickness() const override { return thickness; }
  double contact_energy() override;
  double broken_bond_energy() const override { return energy_broken; }
  bool unstable_is_error() const override { return !unstable_warn; }
  void track_broken_forces(bool on) override { track_broken = on; }
  const double *broken_forces() const override
  {
    return track_broken && broke_now ? broken_f.data() : nullptr;
  }
  // PDBondScaling: the surface correction of isotropic types, per type
  bool scales_bonds(int kind) const override { return kind == BOND_MATRIX && surface; }
  int scale_classes() const override;
  int scale_class(int i) const override;
  double family_scale(int i, int kind, double sum, double class_max) override;

  // graded node sets (pd/graded's per-node horizons d_pd_delta): each node's horizon when
  // they are not all the horizons of their types, the rule for bonds across horizons, and
  // the patch-test correction
  const double *node_horizons() const override;
  bool corrects_patch_test() const override { return graded && patch_graded; }
  double graded_reach(double hi, double dxi, double hj, double dxj) const override;
  double graded_break_horizon(double hi, double hj) const override
  {
    return pdfrac::breaking_horizon(horizon_rule, hi, hj);
  }

  // Silling-Askari bound min_i sqrt(2 rho_i / sum_j V_j c_ij w_ij / |xi_ij|), over intact
  // bonds only or over all bonds of the reference families (c_ij: bond_stiffness)
  double stable_timestep(bool intact_only) override;
  // the sharp bound 2 / omega_max (core/spectral_bound.h) of the bonds intact when first
  // asked for after a build, kept while the families and the bound's inputs stay the same
  double sharp_timestep() override;

  // where one bond loop puts its results (core/bond_loop.h), and a contact candidate pair
  // found at reneighbouring: nodes and contact distance
  using LoopOutput = pdfrac::BondLoopOutput;
  struct ContactPair {
    int i, j;
    double d;
  };

 protected:
  const char *style;    // for the messages
  pdfrac::Model model;
  pdfrac::VolumeRule volume_rule;
  double thickness;
  bool model_set, volume_set, thickness_set, contact_set;
  bool surface;                // energy-based surface correction at build time
  int storage;                 // PDBondModel::Storage
  bool unstable_warn;          // a run gone unstable: WARNING instead of ERROR
  bool families_were_built;    // fix PD_FAMILY held built families (unfix is an error)

  // the damage law (core/damage_law.h) and its values, as the damage keyword set them, and
  // the law the bond loop runs this step (the leaf sets it at the start of the step)
  const pdfrac::DamageLaw *damage_law;
  double damage_values[pdfrac::kMaxDamageParams];
  const pdfrac::DamageLaw *step_law;
  int parse_damage(int iarg, int narg, char **arg);
  const pdfrac::DamageLaw *plain_damage_law() const;
  void write_damage_law(FILE *fp);
  void read_damage_law(FILE *fp);

  // the keywords: every pair_style command starts from the defaults (reset_settings), each
  // keyword goes to parse_setting (a leaf's first, which passes the others on), then
  // check_settings; families once built keep the settings in build_settings()
  virtual std::vector<std::string> setting_keywords() const;
  virtual void reset_settings();
  virtual int parse_setting(const std::string &key, int iarg, int narg, char **arg);
  virtual void check_settings() {}
  virtual std::vector<double> build_settings() const;
  std::string build_settings_names;    // what build_settings() holds, for the message
  void check_model_fits_dimension();

  // graded node sets: found at init_style (find_graded_horizons); a leaf that cannot use
  // them says why (graded_unsupported, empty: it can)
  bool graded, built_graded;    // built_graded: the families were built on a graded set
  pdfrac::HorizonRule horizon_rule;
  bool patch_graded;
  double graded_hmin, graded_hmax;    // smallest and largest node horizon
  mutable std::vector<double> node_h;
  void find_graded_horizons();
  virtual std::string graded_unsupported() const
  {
    return "it has no rule for bonds between nodes of different horizons";
  }
  void parse_graded_setting(const std::string &key, const std::string &val);
  void log_stable_step_by_level();
  void write_graded_restart(FILE *fp);
  void read_graded_restart(FILE *fp);

  // per type pair: the horizon, and the engineering inputs (0 for raw coefficients)
  double **delta;
  double **youngs, **g0;
  void allocate_common();
  void destroy_common();
  void mix_horizon(int i, int j);
  double cut_global;     // largest family cutoff of any type pair
  double max_spacing;    // largest node spacing (from node volumes), for the cutoffs
  // the family cutoff of the type pair (with the contact shell), updating cut_global
  double pair_cutoff(int i, int j);

  // init_style: the checks of the pair and the node set, the leaf's (init_model), then
  // the node spacing, contact and the fixes
  virtual void init_model() {}
  void check_node_volumes();
  void init_fixes();
  class FixPDFamily *family;

  // setup: equal node volumes (find_uniform_volume), the stable time step (a leaf adds its
  // coefficients to what it is computed from) and the checks of the timestep against it
  bool uniform_volume;
  double uniform_v;
  void find_uniform_volume();
  double dt_stable;
  std::vector<double> bound_inputs;    // what the stable time step was computed from
  virtual void add_stable_bound_inputs(std::vector<double> &in) const = 0;
  std::vector<double> stable_bound_inputs();
  void setup_stable_step();
  void check_timestep();
  double *stiffness;    // sum_j V_j c w / |xi| per node, for the stable time step
  int nmax_stiffness;
  double dt_sharp;      // the sharp bound (0: not computed)
  int sharp_version;    // the families' build it was computed on
  std::vector<double> sharp_inputs;
  double lanczos_timestep();
  bool sharp_bound_current(const std::vector<double> &inputs) const;

  // node damage of the damage laws that use it: each node's damage at the previous step
  // and this step's intact family volume
  double *node_damage;
  double *intact_now;
  int nmax_damage;
  void grow_damage_arrays();
  void update_node_damage();
  void recount_node_damage();
  void finish_node_damage();

  // the energy ledger: energy the bonds held when they broke (this rank), and the
  // broken-bond forces (broken_forces())
  double energy_broken;
  bool track_broken, broke_now;
  std::vector<double> broken_f;                             // 3 per node (local + ghost)
  std::vector<double> broken_events;                        // i, j, f_i, f_j of each broken bond
  std::vector<std::vector<double>> broken_events_thread;    // threaded variant: per thread
  bool reverse_broken;                                      // pack_reverse_comm sends broken_f
  void gather_broken_forces(bool any_broke);
  // a leaf's own reverse communication (when not the broken-bond forces)
  virtual int pack_reverse_own(int, int, double *) { return 0; }
  virtual void unpack_reverse_own(int, int *, double *) {}
  // once per step, one collective: a node with a non-finite force is an ERROR; returns
  // whether a bond broke on any rank
  bool check_step(const LoopOutput &total);

  // the loop's output arrays: the LAMMPS ones, and the partners' rows, 32-byte aligned, one
  // set per thread (slot); grown for one slot by the step, for nslots before a parallel
  // region (never inside it)
  LoopOutput serial_output();
  void grow_partner_rows(int nslots);
  double *partner_rows(int slot);
  std::vector<std::vector<double>> partner_store;
  std::vector<int> no_bonds_before;    // zeros: where whole rows start

  // contact: CONTACT_NONE, or 1 + the law's place in core/contact_law.cpp's table (restart
  // files store it: 1 is pmb, as before there were other laws); contact_law: the law and its
  // coefficients. A leaf gives the micromodulus the laws scale with (contact_c0) and
  // whether j gets i's force density (peri/pmb's order)
  enum { CONTACT_NONE = 0 };
  int contact;
  pdfrac::ContactChoice contact_law{nullptr, {0.0, 0.0}};
  double **contact_c0 = nullptr;    // per type pair
  virtual bool contact_same_density() const { return false; }
  void set_contact_law(const pdfrac::ContactLaw *law);
  void write_contact_restart(FILE *fp);
  void read_contact_restart(FILE *fp);
  double contact_radius(double vi, double vj) const;
  double contact_cut;    // largest contact distance (1.35 x node spacing, as peri/pmb)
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
  bool contact_found_now;                 // all candidates were found this step
  // the contact pairs of this step (the full search after reneighbouring), and their
  // distances again when the box changes
  void begin_contact_step(bool scan);
  void contact_loop(int kfrom, int kto, LoopOutput &out);
  bool update_contact_pairs(bool scan);
  int count_contact_moved(int kfrom, int kto) const;
  int count_contact_moved_ghosts() const;
  void refresh_contact_pairs();
  void find_contact_pairs();
  void add_contact_pairs();
  double contact_distance(int i, int j) const;
  double contact_slack() const;
  double contact_slack_max() const;
  template <class Law, int EVFLAG>
  void contact_eval(int kfrom, int kto, LoopOutput &out, const Law &law);
};

}    // namespace LAMMPS_NS

#endif
