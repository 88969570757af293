/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: pair_style pd/lps/omp, pd/lps with OpenMP threads (LAMMPS OPENMP conventions:
   -sf omp or package omp N). The threads share the local rows in contiguous blocks of
   about equal bond counts; each sums the dilatation into its own array (added up before
   the communication) and writes its forces into its own array, which LAMMPS's OPENMP
   package sums. The loops are pd/lps's own, on each thread's rows.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pd/lps/omp,PairPDLPSOMP);
// clang-format on
#else

#ifndef LMP_PAIR_PD_LPS_OMP_H
#define LMP_PAIR_PD_LPS_OMP_H

#include "pair_pd_lps.h"
#include "thr_omp.h"

#include <cstdint>
#include <vector>

namespace LAMMPS_NS {

class PairPDLPSOMP : public PairPDLPS, public ThrOMP {
 public:
  PairPDLPSOMP(class LAMMPS *);
  void compute(int, int) override;
  double memory_usage() override;

 private:
  std::vector<RowShare> shares;    // per thread
  // threads other than the first: their dilatation sums, broken bonds and (compat lps)
  // next node state, each nall long
  std::vector<std::vector<double>> thread_sum, thread_neg_s0, thread_smin;
  std::vector<std::vector<std::pair<int, int>>> thread_broken;
  std::int64_t nonfinite_row = -1;    // a row with a non-finite force on some thread
  void share_rows(int nthreads);
  void threaded_dilatation(int nthreads);
  void threaded_forces(int nthreads, int eflag, int vflag, pdfrac::LpsPeriTracking tracking);
  void add_thread_arrays(std::vector<std::vector<double>> &parts, double *total, bool min, int tid,
                         int nthreads);
  void join_broken(int nthreads);
};

}    // namespace LAMMPS_NS

#endif
#endif
