/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: compute pd/jintegral, the nonlocal peridynamic J-integral of a 2D body
   (Hu, Ha, Bobaru & Silling 2012) on closed rectangular contours around a crack tip
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(pd/jintegral,ComputePDJIntegral);
// clang-format on
#else

#ifndef LMP_COMPUTE_PD_JINTEGRAL_H
#define LMP_COMPUTE_PD_JINTEGRAL_H

#include "compute.h"
#include "core/j_integral.h"

#include <vector>

namespace pdfrac {
class PDBondModel;
}

namespace LAMMPS_NS {

class ComputePDJIntegral : public Compute {
 public:
  ComputePDJIntegral(class LAMMPS *, int, char **);
  ~ComputePDJIntegral() override;
  void init() override;
  void compute_vector() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 private:
  enum Gradient { GRADIENT_AUTO, GRADIENT_CENTRAL, GRADIENT_NONLOCAL };
  std::vector<pdfrac::Contour> contours;
  pdfrac::CrackDirection direction;
  double spacing, radius;    // contour point spacing, fit radius (0: from the nodes)
  bool spacing_set, radius_set;
  int gradient;
  bool warned_no_gradient;

  class FixPDFamily *family;
  pdfrac::PDBondModel *model;
  double thickness;
  double node_spacing, horizon, band;
  std::vector<std::vector<pdfrac::ContourPoint>> points;
  // per contour: the point spacing, the fit radius, the band of nodes whose sums enter it
  // and the horizon of its nodes (a graded set's are those of the level around it)
  struct Resolution {
    double spacing, radius, band, horizon;
  };
  std::vector<Resolution> resolution;
  bool graded;    // the pair's nodes have per-node horizons (pd/graded): each node's own spacing

  // per node (local + ghost): bond sums, then du/dx1
  int nmax;
  double **sums;    // W, D1, D2, nD, K11, K12, K22, B11, B12, B21, B22
  double **grad;    // du1/dx1, du2/dx1
  char *near;       // within `band` of a contour line
  int comm_mode;

  void parse_keywords(int narg, char **arg);
  double keyword_number(int iarg, int k, int narg, char **arg, const char *key);
  int parse_contour(int iarg, int narg, char **arg);
  int parse_direction(int iarg, int narg, char **arg);
  int parse_gradient(int iarg, int narg, char **arg);
  void setup_contours();
  void graded_resolution(const double *h, double vall);
  void check_contours_in_body();
  void grow();
  void bond_sums();
  void gradients();
  double contour_term(int k);
  double domain_term(int k);
};

}    // namespace LAMMPS_NS

#endif
#endif
