/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: pair_style pd/bond/omp, pd/bond with OpenMP threads (LAMMPS OPENMP conventions:
   -sf omp or package omp N). The threads share the local nodes; each writes its forces
   into its own array, which LAMMPS's OPENMP package sums. With ghost nodes, the bonds to
   them go to the first thread, which writes the ghosts in LAMMPS's communication: no other
   thread reads or writes a ghost (a cache line moved between cores costs as much as
   hundreds of bonds on some machines).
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
  void *extract(const char *, int &) override;
  double memory_usage() override;

 protected:
  bool stencil_supported() const override { return false; }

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

  // ghosts on the first thread: it takes every bond to a ghost node, the others the bonds
  // [0, shared_end[i]) of the rows handed over to them (thread_first[1...nthreads] splits
  // those); rows ordered local partners first
  bool ghosts_on_first;
  double ghost_share;    // of the first thread's work, the bonds to ghosts (0: not used)
  std::vector<int> shared_end;
  int shared_nlocal;               // the local nodes when the bonds were shared out
  int shared_version;              // FixPDFamily::partner_version() of that share
  std::vector<int> local_first;    // per row: its bonds to local nodes, ahead of the others
  std::vector<int> row_lowest, row_highest;    // per row: [lowest, highest) it writes
  int ordered_version;                         // FixPDFamily::partner_version() the order is for
  bool rows_ordered;                           // false once bonds were removed without keeping it
  // the local nodes [lowest, highest) each thread writes (its forces for the sum after the
  // loops)
  std::vector<int> lowest_written, highest_written;
  // the rows each thread visits, in order: thread t's are [row_start[t], row_start[t + 1])
  std::vector<int> row_list, row_start;
  std::vector<std::vector<std::pair<int, int>>> broken_by_thread;
  std::vector<ContactPair> contact_scratch;
  int local_contact_pairs;
  void share_bonds(int nlocal, int nthreads);
  static double row_visit_cost(int bonds);
  void order_rows_local_first(int nlocal);
  void hand_over_rows(int nlocal, int nthreads, double &first, double &others);
  void list_thread_rows(int nlocal, int nthreads, double others_total);

  // one step's sharing: the node sum the law scatters (and how it combines), the contact
  // scan's count (the threads that have counted, plus kMovedFlag if one found a node out of
  // its slack: one atomic word, so that no memory order between two is needed), and the
  // threads' totals
  struct StepShare {
    static constexpr int kMovedFlag = 1 << 20;
    double *sum = nullptr;
    bool max_sum = false, scan = false, sum_here = false;
    int count_state = 0;
    bigint nbreak = 0;
    double eng_broken = 0.0;
    tagint nonfinite = 0;
  };
  void prepare_thread_sums(StepShare &share, int nthreads);
  LoopOutput thread_output(int tid, class ThrData *thr, const StepShare &share);
  void count_moved_on_thread(int tid, StepShare &share);
  void thread_bond_loop(int tid, LoopOutput &out);
  void refresh_if_moved(StepShare &share);
  void thread_contact_loop(int tid, LoopOutput &out, bool sum_here);
  void combine_thread_sums(const StepShare &share);
  void sum_thread_forces(int tid);
  void order_contact_pairs_local_first();
  bool can_sum_forces_here() const;
  void remove_broken_bonds();
};

}    // namespace LAMMPS_NS

#endif
#endif
