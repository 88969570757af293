/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/lps/omp (see the header)
------------------------------------------------------------------------- */

#include "pair_pd_lps_omp.h"

#include "atom.h"
#include "comm.h"
#include "fix_pd_family.h"
#include "suffix.h"
#include "timer.h"

#include <algorithm>
#include <cfloat>

#include "omp_compat.h"

using namespace LAMMPS_NS;

PairPDLPSOMP::PairPDLPSOMP(LAMMPS *lmp) : PairPDLPS(lmp), ThrOMP(lmp, THR_PAIR)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

/* ----------------------------------------------------------------------
   one step as pd/lps's, each loop on the threads' shares of the rows
------------------------------------------------------------------------- */

void PairPDLPSOMP::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  LoopOutput out = begin_step();
  const int nthreads = comm->nthreads;
  share_rows(nthreads);
  threaded_dilatation(nthreads);
  finish_dilatation();
  const pdfrac::LpsPeriTracking tracking = begin_force_rows();
  threaded_forces(nthreads, eflag, vflag, tracking);
  end_force_rows(tracking);
  join_broken(nthreads);
  // (the bond energies and virial are in already, from each thread)
  pdfrac::LpsLoopOutput none;
  none.nonfinite_row = nonfinite_row;
  end_step(out, none);
}

// contiguous blocks of rows with about equal numbers of bonds
void PairPDLPSOMP::share_rows(int nthreads)
{
  const int nlocal = atom->nlocal;
  const std::size_t total = row_first_bond[nlocal];
  shares.resize(nthreads);
  int from = 0;
  for (int t = 0; t < nthreads; t++) {
    int to = nlocal;
    if (t + 1 < nthreads) {
      const std::size_t target = total * (t + 1) / nthreads;
      to = (int) (std::lower_bound(row_first_bond.begin(), row_first_bond.end(), target) -
                  row_first_bond.begin());
      to = std::max(from, std::min(to, nlocal));
    }
    shares[t] = RowShare{from, to, row_first_bond[from]};
    from = to;
  }
  const size_t nall = (size_t) atom->nlocal + atom->nghost;
  thread_sum.resize(nthreads);
  thread_broken.resize(nthreads);
  for (int t = 1; t < nthreads; t++) thread_sum[t].assign(nall, 0.0);
  for (auto &b : thread_broken) b.clear();
  nonfinite_row = -1;
}

void PairPDLPSOMP::threaded_dilatation(int nthreads)
{
#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, atom->nlocal, nthreads);
    double *sum = tid == 0 ? theta : thread_sum[tid].data();
    dilatation_rows(shares[tid], sum, tid == 0 ? broken_now : thread_broken[tid], true);
    sync_threads();
    add_thread_arrays(thread_sum, theta, false, tid, nthreads);
  }
}

void PairPDLPSOMP::threaded_forces(int nthreads, int eflag, int vflag,
                                   pdfrac::LpsPeriTracking tracking)
{
  const bool full = tracking == pdfrac::LpsPeriTracking::Full;
  const size_t nall = (size_t) atom->nlocal + atom->nghost;
  if (full) {
    thread_neg_s0.resize(nthreads);
    thread_smin.resize(nthreads);
    for (int t = 1; t < nthreads; t++) {
      thread_neg_s0[t].assign(nall, DBL_MAX);
      thread_smin[t].assign(nall, DBL_MAX);
    }
  }
#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, atom->nlocal, nthreads);
    ThrData *thr = fix->get_thr(tid);
    thr->timer(Timer::START);
    ev_setup_thr(eflag, vflag, (int) nall, eatom, vatom, nullptr, thr);
    // (each thread's per-atom energy and virial slice, as ev_setup_thr laid them out)
    pdfrac::LpsLoopOutput lout = loop_output(eflag_atom ? eatom + tid * nall : nullptr,
                                             vflag_atom ? vatom + tid * nall : nullptr);
    lout.f = thr->get_f()[0];
    lout.broken = tid == 0 ? &broken_now : &thread_broken[tid];
    pdfrac::LpsPeriBreaking peri = peri_state;
    if (full && tid > 0) {
      peri.neg_s0_next = thread_neg_s0[tid].data();
      peri.smin_next = thread_smin[tid].data();
    }
    if (tid == 0 && eflag_either) tally_dilatation_energy(lout);
    force_rows(shares[tid], lout, evflag != 0, tracking, &peri);
#if defined(_OPENMP)
#pragma omp critical
#endif
    {
      eng_vdwl += lout.eng;
      for (int k = 0; k < 6; k++) virial[k] += lout.virial[k];
      if (lout.nonfinite_row >= 0 && nonfinite_row < 0) nonfinite_row = lout.nonfinite_row;
    }
    if (full && nthreads > 1) {
      sync_threads();
      add_thread_arrays(thread_neg_s0, peri_state.neg_s0_next, true, tid, nthreads);
      add_thread_arrays(thread_smin, peri_state.smin_next, true, tid, nthreads);
    }
    thr->timer(Timer::PAIR);
    reduce_thr(this, eflag, vflag, thr);
  }
}

// the other threads' node arrays into the first's (summed, or their minimum); each thread
// takes a block of the nodes
void PairPDLPSOMP::add_thread_arrays(std::vector<std::vector<double>> &parts, double *total,
                                     bool min, int tid, int nthreads)
{
  if (nthreads < 2) return;
  const size_t nall = (size_t) atom->nlocal + atom->nghost;
  const size_t lo = nall * tid / nthreads, hi = nall * (tid + 1) / nthreads;
  for (int t = 1; t < nthreads; t++) {
    const double *p = parts[t].data();
    if (min)
      for (size_t i = lo; i < hi; i++) total[i] = std::min(total[i], p[i]);
    else
      for (size_t i = lo; i < hi; i++) total[i] += p[i];
  }
}

// the threads' broken bonds after the first's: ascending rows, as the blocks are
void PairPDLPSOMP::join_broken(int nthreads)
{
  for (int t = 1; t < nthreads; t++)
    broken_now.insert(broken_now.end(), thread_broken[t].begin(), thread_broken[t].end());
}

double PairPDLPSOMP::memory_usage()
{
  double bytes = PairPDLPS::memory_usage();
  for (const auto *parts : {&thread_sum, &thread_neg_s0, &thread_smin})
    for (const auto &p : *parts) bytes += (double) p.capacity() * sizeof(double);
  return bytes;
}
