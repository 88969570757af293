/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: bond families of peridynamic nodes (internal fix, created by the pair style).
   Each bond is stored once, on the node from which its reference vector points into the
   lower half space (z first; between two horizons of a graded set on the node of the
   smaller), as its partner and its geometry (types, reference length,
   weight, no-fail flag; on graded sets also the partner's volume and the breaking horizon).
   On grids a family holds few distinct geometries: they are kept in one global table and a
   bond stores a 2-byte index into it; node sets with more distinct geometries store them
   per bond. A broken bond is removed from its row (the node keeps
   the count). A bond's partner is its local index from each reneighbouring until atoms
   move in memory (exchange, sorting, another fix), and its atom ID otherwise: 6 bytes
   per bond in all with the table and 4-byte IDs.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(PD_FAMILY,FixPDFamily);
// clang-format on
#else

#ifndef LMP_FIX_PD_FAMILY_H
#define LMP_FIX_PD_FAMILY_H

#include "atom.h"
#include "fix.h"

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/horizon_rule.h"
#include "core/lamina_fit.h"

namespace pdfrac {
class PDBondModel;
class PDBondScaling;
}    // namespace pdfrac

namespace LAMMPS_NS {

class FixPDFamily : public Fix {
 public:
  // what a bond is, apart from its end nodes; shared by all bonds with the same values
  struct Geometry {
    int itype, jtype;    // types of the storing node and of the partner at build time
    double r0;           // reference length
    double weight;       // partial volume x kernel shape x stiffness scaling factor
    int kind;            // PDBondModel::BondKind: matrix or fiber bond
    // graded node sets (0 otherwise): the partner's volume and the horizon with which the
    // bond breaks, so that the loop reads neither of the partner's own
    double vj, hbreak;
  };
  // largest table: 16-bit index = 2 x entry + no-fail bit
  static constexpr int kMaxTable = 32767;
  static constexpr std::uint16_t NOFAIL_BIT = 1;
  // per-bond storage keeps the no-fail flag and the bond kind in one byte
  static constexpr unsigned char DIRECT_NOFAIL = 1, DIRECT_FIBER = 2;

  // the ID pair_style pd/bond gives this fix (reserved for it), and the fix of the bond
  // families: the fix with that ID, nullptr when there is none or it is of another style
  static constexpr const char *family_id() { return "PD_FAMILY"; }
  static FixPDFamily *find(Modify *);

  FixPDFamily(class LAMMPS *, int, char **);
  ~FixPDFamily() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void min_pre_exchange() override { pre_exchange(); }
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_setup(int) override {}
  void min_post_neighbor() override { post_neighbor(); }
  void post_run() override;

  double compute_vector(int) override;
  double memory_usage() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // rows of length maxbond, for local atoms only: the intact bonds of each node
  int maxbond;
  int *nbond;      // intact bonds stored on the node
  int *nbroken;    // bonds stored on the node that broke (and were removed)
  // a row split in two parts (pair_style pd/bond stencil yes): the bonds [0, nfirst[i]) and
  // [nfirst[i], nbond[i]); -1: not split (the row's order moved with the node, but only
  // sorting within a processor keeps the split, not migration or removals of one part)
  int *nfirst;
  tagint **partner;    // local index in local mode, atom ID otherwise
  double *vfamily0;    // initial family volume sum_j weight V_j of each node
  // the model's per-node sum over the family as built (PDBondModel::keeps_family_sum), local
  // and, after forward_array, ghost nodes; nullptr if the model keeps none
  const double *family_sum0() const { return state_sums ? sum0 : nullptr; }
  double *family_sum0_mutable() { return state_sums ? sum0 : nullptr; }
  double *vfiber0;    // the part of it in fiber bonds (models with fiber bonds only)

  // partners as local indices (during runs, after reneighbouring) or atom IDs. With
  // pair_style pd/bond stencil yes the second parts of split rows keep their atom IDs
  // through reneighbourings during a run (the stencil finds the nodes by position):
  // holds_id says which entries are IDs, ensure_local makes every entry a local index
  bool local_indices() const { return local_mode; }
  void ensure_local();
  bool holds_id(int i, int b) const
  {
    return !local_mode || (second_ids && nfirst[i] >= 0 && b >= nfirst[i]);
  }
  tagint partner_tag(int i, int b) const
  {
    return holds_id(i, b) ? partner[i][b] : index_tags[partner[i][b]];
  }
  // the local index of a partner, also of one that holds an ID (-1: not on this rank)
  int partner_local(int i, int b) const;
  // the pair asks that the second parts keep their IDs at the next reneighbourings
  void keep_second_parts_as_ids(bool on) { keep_second_ids = on; }
  bool second_parts_as_ids() const { return second_ids; }

  // geometry: table index per bond (table storage) or the values per bond (direct)
  bool table_storage() const { return use_table; }
  const std::vector<Geometry> &geometry_table() const { return table; }
  const std::uint16_t *const *geometry_index() const { return gindex; }
  const double *const *direct_r0() const { return r0_direct; }
  const double *const *direct_weight() const { return weight_direct; }
  // bit DIRECT_NOFAIL: no-fail, bit DIRECT_FIBER: a fiber bond
  const unsigned char *const *direct_flags() const { return nofail_direct; }
  // changes whenever the table or the per-bond geometry is rebuilt (build, restart)
  int geometry_version() const { return version; }
  // graded sets: the nodes' volumes and horizons (a checksum, the same on every rank) now,
  // and when the table took the partners' values (0: it did not)
  std::uint64_t partner_signature() const;
  std::uint64_t table_partner_signature() const { return table_signature; }

  double r0(int i, int b) const
  {
    return use_table       ? table[gindex[i][b] >> 1].r0
           : build_indexed ? build_table[build_index[i][b]].r0
                           : r0_direct[i][b];
  }
  double weight(int i, int b) const
  {
    return use_table       ? table[gindex[i][b] >> 1].weight
           : build_indexed ? build_table[build_index[i][b]].weight
                           : weight_direct[i][b];
  }
  bool nofail(int i, int b) const
  {
    return use_table ? (gindex[i][b] & NOFAIL_BIT) != 0
                     : nofail_direct && (nofail_direct[i][b] & DIRECT_NOFAIL) != 0;
  }
  int kind(int i, int b) const
  {
    return use_table       ? table[gindex[i][b] >> 1].kind
           : build_indexed ? build_table[build_index[i][b]].kind
                           : (nofail_direct[i][b] & DIRECT_FIBER ? 1 : 0);
  }
  // does any bond family hold fiber bonds (then vfiber0 exists)
  bool has_fibers() const { return fibers; }
  double bytes_per_bond() const;

  // bonds of node i that broke: removed (indices ascending), the node counts them
  void remove_bonds(int i, const int *b, int n);
  // the same, keeping the row's bonds [0, *split) and [*split, nbond) apart (*split follows)
  void remove_bonds(int i, const int *b, int n, int *split);

  // row i's bonds with second[b] == 0 ahead of the others, each part in its order; returns
  // how many there are (table storage only: the other storage keeps its order, returns -1)
  int partition_row(int i, const unsigned char *second);
  // each row's bonds to local partners ahead of those to ghosts, in their order; the number
  // of each row's bonds to local partners in local_first[i]
  void order_local_partners_first(int *local_first);
  // changes whenever the partners' indices or the order of the bonds in the rows may have
  // changed other than by remove_bonds (reneighbouring, build, pre-cracks)
  int partner_version() const { return partner_version_; }

  bool built() const { return built_flag != 0; }
  // the patch-test correction of the last build on a graded set: smallest and largest bond
  // factor, residual, iterations, bonds changed, held nodes near a change (empty: none ran)
  std::vector<double> patch_summary;
  // true until the first force computation after the families were built here
  bool fresh;
  double dt_stable;       // stable time step of the families, set by the pair at setup
  double dt_reference;    // the same for the families as built (0: not yet known)

  bigint count_broken() const;

  // sum[i] = sum over the bonds of node i (stored on either end) of value(i, j, b) times
  // the other node's volume; ghost parts summed onto their owners
  template <class Value> void sum_over_bonds(double *sum, Value value);
  // visit(i, j, b) for every bond b of every local row i (j: a local or ghost index)
  template <class Visit> void for_each_bond(Visit visit);

  // where a caller of node_damage left off: with the same intact array passed again, only
  // the bonds broken since are subtracted (the sum over all bonds after reneighbouring)
  struct DamageCursor {
    int partner_version = -1, log_generation = -1, nall = -1, kind = -2;
    size_t logged = 0;
    void reset() { partner_version = -1; }
  };
  // damage of every local node, 1 - intact / initial family volume (0 before the build),
  // over all bonds (kind -1) or the bonds of one kind; intact: nall entries, the caller's
  // own between calls when it passes a cursor
  void node_damage(double *damage, double *intact, int kind = -1, DamageCursor *cursor = nullptr);
  bigint damage_sums_since_last;    // node_damage calls that subtracted only (tests)

  // ghost communication of any per-atom array (local + ghost entries)
  void forward_array(double *values, int width);
  void reverse_sum_array(double *values, int width = 1);
  void reverse_min_array(double *values);

 private:
  int built_flag;
  int grown;          // per-atom entries initialised so far
  int grown_fiber;    // the same for vfiber0
  bool state_sums;    // the model keeps a per-node sum of the family as built (sum0)
  double *sum0;
  int grown_sum0;
  int nrows;    // rows allocated (local atoms only, plus room to grow)
  bool local_mode;
  bool keep_second_ids = false;    // asked for by the pair (stencil yes)
  bool second_ids = false;         // the second parts of split rows hold IDs now
  class NeighList *list;
  bigint nbond_total;
  bool use_table;
  std::vector<Geometry> table;
  std::uint64_t table_signature;     // partner_signature() when the table was made
  std::vector<tagint> index_tags;    // the ID behind each local index of the rows
  std::uint16_t **gindex;
  double **r0_direct, **weight_direct;
  // per-bond flags of per-bond storage; a table's build has none (its geometry holds the
  // fiber kind, the no-fail marks come after the table): a byte per bond less at its peak
  unsigned char **nofail_direct;
  // while the families are built: each bond's geometry an index into the distinct values
  // found so far (2 bytes per bond instead of 16 for length and weight) until
  // compress_geometry() makes the table, or the per-bond arrays if there are too many
  struct GeometryHash {
    std::size_t operator()(const Geometry &g) const;
  };
  struct GeometryEqual {
    bool operator()(const Geometry &a, const Geometry &b) const;
  };
  bool build_indexed;
  std::uint16_t **build_index;
  std::vector<Geometry> build_table;
  std::unordered_map<Geometry, std::uint32_t, GeometryHash, GeometryEqual> build_lookup;
  bool intern_build_geometry(const Geometry &g, std::uint32_t &index);
  // the geometry of a bond from i to j (local or ghost), node_h: the model's node horizons
  Geometry bond_geometry(const pdfrac::PDBondModel *model, const double *node_h, int i, int j,
                         double r0, double w, int kind) const;
  void expand_build_geometry();
  void release_build_geometry();
  void ensure_direct_flags();
  void set_build_weight(int i, int b, double w);
  int version;
  int partner_version_;
  bool fibers;
  pdfrac::PDBondScaling *scaling = nullptr;    // the pair style's, found at each build
  // the bonds broken since the partners were last renumbered, for node_damage's cursors
  struct BrokenBond {
    int i, j, kind;
    double weight;
  };
  std::vector<BrokenBond> broken_log;
  int log_generation;    // changes when the log is emptied without a renumbering
  void partners_renumbered();

  double *comm_array;    // what forward/reverse communication moves
  int comm_width;
  bool comm_reverse_min;    // reverse communication keeps the smaller value, not the sum

  // the candidate pairs of a build: the occasional list's, or a graded set's own
  struct Candidates {
    int inum;
    const int *ilist, *numneigh;
    int *const *firstneigh;
  };
  Candidates candidates{0, nullptr, nullptr, nullptr};
  std::vector<int> graded_ilist, graded_numneigh;
  std::vector<std::vector<int>> graded_blocks;    // the rows of graded_firstneigh
  std::vector<int> graded_block_end;              // one past the last row of each block
  std::vector<double> graded_nearest2;
  std::vector<int *> graded_firstneigh;
  void find_candidates(pdfrac::PDBondModel *model);
  void find_graded_candidates(pdfrac::PDBondModel *model);
  void release_candidates();

  void build_families(bool from_reference = false);
  std::vector<double> move_to_reference_positions();
  std::vector<double> count_partners(pdfrac::PDBondModel *model);
  void store_bonds(pdfrac::PDBondModel *model);
  void log_build(pdfrac::PDBondModel *model);
  // which node of a pair stores its bond (xi = x_j - x_i; node_h null on uniform sets)
  static bool owns_bond(const double *xi, const double *node_h, int i, int j);
  // visit(i, j, r0, weight, kind) for each bond; each(i, j, r0^2) for every pair of the list;
  // row_done(ii) after the ii-th row
  template <class Visit, class Each, class RowDone>
  void scan_candidate_bonds(pdfrac::PDBondModel *model, Visit visit, Each each, RowDone row_done);
  template <class Visit, class Each>
  void scan_candidate_bonds(pdfrac::PDBondModel *model, Visit visit, Each each)
  {
    scan_candidate_bonds(model, visit, each, [](int) {});
  }
  template <class Visit> void scan_candidate_bonds(pdfrac::PDBondModel *model, Visit visit)
  {
    scan_candidate_bonds(model, visit, [](int, int, double) {});
  }

  // checks of the input before and after a build, each an ERROR (or WARNING) on all ranks
  // that names the cause; see the .cpp
  void check_2d_plane(pdfrac::PDBondModel *model);
  void check_neighbor_bins(pdfrac::PDBondModel *model);
  void box_after_reset(double *all, double *vall, double *box, bool *shrunk);
  void check_node_volumes(pdfrac::PDBondModel *model);
  void check_build_memory(pdfrac::PDBondModel *model);
  std::vector<double> build_memory_samples(double &vmin_all);
  void count_sample_neighbors(const std::vector<double> &picked, double &neigh_max,
                              double &neigh_mean, double &stored_max);
  void check_build_memory_room(double list_bytes, double row_bytes, double neigh_max,
                               double stored_max);
  void check_nearest_nodes(pdfrac::PDBondModel *model, const std::vector<double> &nearest,
                           tagint dup_lo, tagint dup_hi);
  void check_families_not_empty(pdfrac::PDBondModel *model, const std::vector<double> &nearest);
  double largest_horizon(pdfrac::PDBondModel *model, int itype) const;

  // the horizon of every type pair at the build ((ntypes + 1)^2, empty: unknown, from a
  // restart file written before it was kept), to tell a horizon changed between runs
  std::vector<double> build_horizon;
  int build_ntypes;
  bigint precrack_cut;     // bonds cut by pre-cracks since the build (cut again at a rebuild)
  bool rebuild_pending;    // the horizon changed before any bond broke: rebuild at setup
  std::vector<std::string> horizon_changes;    // what changed, logged at the rebuild
  void record_build_horizons(pdfrac::PDBondModel *model);
  bool horizons_changed(pdfrac::PDBondModel *model);
  void correct_grid_anisotropy(pdfrac::PDBondModel *model);
  // lamina types fitted to Qbar (fix_pd_family_lamina.cpp, core/lamina_fit.h)
  bool lamina_targets(pdfrac::PDBondModel *model, bool fitted_only,
                      std::vector<pdfrac::LaminaTarget> &target, std::vector<char> &flag);
  void find_lamina_bulk(pdfrac::PDBondModel *model);
  void fit_lamina_moments(pdfrac::PDBondModel *model);
  void report_lamina(pdfrac::PDBondModel *model);
  std::vector<double> measure_lamina_bulk(pdfrac::PDBondModel *model,
                                          const std::vector<pdfrac::LaminaTarget> &target);
  struct BondEnd {
    int node, other;    // the node the bond is seen from, and its partner
    double dx, dy;      // from node to partner
  };
  template <class Visit> void for_each_bond_end(int kind_only, Visit visit);
  // what fit_lamina_moments' steps pass on
  struct LaminaFit {
    pdfrac::PDBondModel *model;
    pdfrac::PDBondScaling *scaling;
    std::vector<pdfrac::LaminaTarget> target;    // per node (local + ghost)
    std::vector<char> fitted;                    // per node: a lamina node fitted to Qbar
    std::vector<double> bulk;                    // per node: 1 in the bulk of a fitted class
    int nclass;
    std::vector<double> band, mu;                     // per node: fiber band, its tilt
    std::vector<double> bulk_volume, along;           // per class: bulk volume, fiber sum
    std::vector<double> q_fiber, qbar, rest, a;       // per class (qbar, rest, a: 5 each)
    std::vector<std::pair<int, int>> unused_fiber;    // fiber bonds of weight 0 (row, bond)
    int cls(int i) const;
    double deviation(const BondEnd &e) const;
    double offset(const BondEnd &e) const;
    double fiber_end(const BondEnd &e) const;
    double matrix_end(int node, double n1, double n2) const;
  };
  double fit_stiffness(const LaminaFit &f, const BondEnd &e, int i, int b, int kind) const;
  void fit_fiber_bands(LaminaFit &f);
  void fit_fiber_weights(LaminaFit &f);
  void fit_class_targets(LaminaFit &f);
  void fit_fiber_factor(LaminaFit &f);
  void fit_matrix_factors(LaminaFit &f);
  void warn_lamina_residual(const LaminaFit &f, const std::vector<pdfrac::MomentFitSums> &sums_all);
  void set_matrix_weights(LaminaFit &f);
  void raise_surface_families(LaminaFit &f);
  void record_lamina_fit(const LaminaFit &f);
  void drop_build_bonds(const std::vector<std::pair<int, int>> &bonds);
  std::vector<double> lamina_bulk;           // per node (local + ghost): 1 in a lamina's bulk
  std::vector<double> lamina_fit_factors;    // per class: smallest and largest matrix factor
  std::vector<double> lamina_fit_band;       // per class: widest fiber band (node spacings)
  void scale_bond_stiffness(pdfrac::PDBondModel *model);
  // graded node sets: the bond factors of the patch-test correction (fix_pd_family_graded.cpp)
  void correct_patch_test(pdfrac::PDBondModel *model);
  struct PatchBonds {
    std::vector<pdfrac::PatchBond> bonds;      // those the correction may scale
    std::vector<std::pair<int, int>> where;    // their rows and places
    std::vector<double> fixed;                 // the others' third moments, per node
  };
  std::vector<double> patch_band(const double *h);
  void list_patch_bonds(pdfrac::PDBondModel *model, const std::vector<double> &near,
                        PatchBonds &out);
  void report_patch_correction(const pdfrac::PatchCorrection &result, size_t nlisted,
                               const std::vector<char> &held);
  std::vector<char> held_nodes(pdfrac::PDBondModel *model, const std::vector<char> &which);
  void compress_geometry();
  bool distinct_local_geometries(std::vector<Geometry> &mine);
  void set_nofail(int i, int b, bool on);

  // first_parts_only: the second parts of split rows keep their IDs
  void to_local(bool first_parts_only = false);
  void second_parts_to_local();
  // IDs to local indices in each row's range [from(i), to(i)): the nodes of the IDs that
  // no rank holds now, lost and lost_tags
  template <class From, class To>
  void map_ids(From from, To to, std::vector<std::pair<int, int>> &lost,
               std::vector<tagint> &lost_tags);
  void resolve_lost(const std::vector<std::pair<int, int>> &lost,
                    const std::vector<tagint> &lost_tags);
  bool may_keep_second_ids() const;
  void to_tags();
  // with the partners as IDs, index_tags keeps each node's own ID of then (moved with the
  // node): a command that gives atoms new IDs between runs is found by it
  void keep_own_tag(int i, tagint t);
  void check_ids_unchanged();
  bigint remove_bonds_to_deleted(const std::vector<std::pair<int, int>> &lost,
                                 const std::vector<tagint> &lost_tags);
  void keep_index_tags();
  bool indices_still_valid() const;
  int pack_exchange_ids(int i, double *buf) const;
  void compute_family_volumes();
  void apply_precracks_and_nofail(bool built_now);
  void set_exchange_size();
  int values_per_bond() const { return use_table ? 2 : 4; }
  int values_per_node() const { return 3 + (fibers ? 1 : 0) + (state_sums ? 1 : 0); }
  void ensure_rows(int n);
  void free_rows();
  void allocate_rows(int n);
  void copy_bond(int i, int from, int to);
};

template <class Visit> void FixPDFamily::for_each_bond(Visit visit)
{
  // between runs the partners are IDs: local indices for this pass only
  const bool ids = !local_mode;
  ensure_local();
  for (int i = 0; i < atom->nlocal; i++) {
    const tagint *const pi = partner[i];
    for (int b = 0; b < nbond[i]; b++) visit(i, (int) pi[b], b);
  }
  if (ids) to_tags();
}

template <class Value> void FixPDFamily::sum_over_bonds(double *sum, Value value)
{
  // between runs the partners are IDs: local indices for this sum only
  const bool ids = !local_mode;
  ensure_local();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double *vfrac = atom->vfrac;
  for (int i = 0; i < nall; i++) sum[i] = 0.0;
  for (int i = 0; i < nlocal; i++) {
    // the row's own sum in a register: added to sum[i] in memory, each bond would wait for
    // the previous one's store (sum[j] may be sum[i] as far as the compiler knows)
    const tagint *const pi = partner[i];
    const double vi = vfrac[i];
    double si = 0.0;
    for (int b = 0; b < nbond[i]; b++) {
      const int j = (int) pi[b];
      const double v = value(i, j, b);
      si += v * vfrac[j];
      sum[j] += v * vi;
    }
    sum[i] += si;
  }
  if (ids) to_tags();
  reverse_sum_array(sum);
}

}    // namespace LAMMPS_NS

#endif
#endif
