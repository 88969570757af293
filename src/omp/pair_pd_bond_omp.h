/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: pair_style pd/bond/omp, pd/bond with OpenMP threads (LAMMPS OPENMP conventions:
   -sf omp or package omp N). The threads share the local nodes; each writes its forces
   into its own array, which LAMMPS's OPENMP package sums.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pd/bond/omp,PairPDBondOMP);
// clang-format on
#else

#ifndef LMP_PAIR_PD_BOND_OMP_H
#define LMP_PAIR_PD_BOND_OMP_H

#include "pair_pd_bond.h"
#include "thr_omp.h"

#include <vector>

namespace LAMMPS_NS {

class PairPDBondOMP : public PairPDBond, public ThrOMP {
 public:
  PairPDBondOMP(class LAMMPS *);
  ~PairPDBondOMP() override;
  void compute(int, int) override;
  double memory_usage() override;

 private:
  // threads other than the first keep their node sums (next s0, intact volume) here
  double *thread_sums;
  bigint nthread_sums;
  // each thread's first node: the threads get equal numbers of bonds, not of nodes (bonds
  // are stored once, so their count per node varies); found again when bonds broke or
  // the nodes changed
  std::vector<int> thread_first;
  bool bonds_changed;
  void split_nodes_by_bonds(int nlocal, int nthreads);
};

}    // namespace LAMMPS_NS

#endif
#endif
