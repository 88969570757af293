/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: bond families of peridynamic nodes (internal fix, created by the pair style).
   Each bond is stored once, on the node from which its reference vector points into the
   upper half space, with the partner's ID, the partner's local index (refreshed at
   reneighbouring), a state, and its geometry: the types, reference length and weight.
   On grids a family holds few distinct geometries, so they are kept in one global table
   and a bond stores a 2-byte index into it (11 bytes per bond); node sets with more
   distinct geometries store them per bond.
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
#include <vector>

namespace PDFRAC_NS {
class PDBondModel;
}

namespace LAMMPS_NS {

class FixPDFamily : public Fix {
 public:
  // bond state bits
  static constexpr unsigned char BROKEN = 1;
  static constexpr unsigned char NOFAIL = 2;

  // what a bond is, apart from its end nodes; shared by all bonds with the same values
  struct Geometry {
    int itype, jtype;    // types of the storing node and of the partner at build time
    double r0;           // reference length
    double weight;       // partial volume x kernel shape x surface factor
  };
  // largest table: the index is 16 bits
  static constexpr int kMaxTable = 65535;

  FixPDFamily(class LAMMPS *, int, char **);
  ~FixPDFamily() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_setup(int) override {}
  void min_post_neighbor() override { post_neighbor(); }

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

  // per-bond rows of length maxbond, for local atoms only; partner_local valid since the
  // last reneighbouring (-1 for a broken bond whose partner is not near)
  int maxbond;
  int *nbond;
  tagint **partner;
  int **partner_local;
  unsigned char **state;
  double *vfamily0;    // initial family volume sum_j weight V_j of each node

  // geometry: table index per bond (table storage) or the values per bond (direct)
  bool table_storage() const { return use_table; }
  const std::vector<Geometry> &geometry_table() const { return table; }
  const std::uint16_t *const *geometry_index() const { return gindex; }
  const double *const *direct_r0() const { return r0_direct; }
  const double *const *direct_weight() const { return weight_direct; }
  // changes whenever the table or the per-bond geometry is rebuilt (build, restart)
  int geometry_version() const { return version; }

  double r0(int i, int b) const { return use_table ? table[gindex[i][b]].r0 : r0_direct[i][b]; }
  double weight(int i, int b) const
  {
    return use_table ? table[gindex[i][b]].weight : weight_direct[i][b];
  }
  double bytes_per_bond() const;

  bool built() const { return built_flag != 0; }
  // true until the first force computation after the families were built here
  bool fresh;
  double dt_stable;    // stable time step of the families, set by the pair at setup

  bigint count_broken() const;

  // sum[i] = sum over the bonds of node i (stored on either end, intact ones only if asked)
  // of value(i, j, b) times the other node's volume; ghost parts summed onto their owners
  template <class Value> void sum_over_bonds(bool intact_only, double *sum, Value value);

  // ghost communication of any per-atom array (local + ghost entries)
  void forward_array(double *values, int width);
  void reverse_sum_array(double *values);

 private:
  int built_flag;
  int grown;    // per-atom entries initialised so far
  int nrows;    // rows allocated (local atoms only, plus room to grow)
  class NeighList *list;
  bigint nbond_total;
  bool use_table;
  std::vector<Geometry> table;
  std::uint16_t **gindex;
  double **r0_direct, **weight_direct;
  int version;

  double *comm_array;    // what forward/reverse communication moves
  int comm_width;

  void build_families();
  template <class Visit> void scan_candidate_bonds(PDFRAC_NS::PDBondModel *model, Visit visit);
  void correct_surface_stiffness(PDFRAC_NS::PDBondModel *model);
  void compress_geometry();

  void refresh_partner_indices();
  void compute_family_volumes();
  void apply_precracks_and_nofail();
  void set_exchange_size();
  int values_per_bond() const { return use_table ? 3 : 4; }
  void ensure_rows(int n);
  void free_rows();
  void allocate_rows(int n);
};

template <class Value> void FixPDFamily::sum_over_bonds(bool intact_only, double *sum, Value value)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double *vfrac = atom->vfrac;
  for (int i = 0; i < nall; i++) sum[i] = 0.0;
  for (int i = 0; i < nlocal; i++)
    for (int b = 0; b < nbond[i]; b++) {
      if (intact_only && (state[i][b] & BROKEN)) continue;
      const int j = partner_local[i][b];
      if (j < 0) continue;
      const double v = value(i, j, b);
      sum[i] += v * vfrac[j];
      sum[j] += v * vfrac[i];
    }
  reverse_sum_array(sum);
}

}    // namespace LAMMPS_NS

#endif
#endif
