/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond/omp
------------------------------------------------------------------------- */

#include "pair_pd_bond_omp.h"

#include "atom.h"
#include "comm.h"
#include "memory.h"
#include "neighbor.h"
#include "fix_pd_family.h"
#include "suffix.h"

#include <cfloat>

#include "omp_compat.h"

using namespace LAMMPS_NS;

PairPDBondOMP::PairPDBondOMP(LAMMPS *lmp) :
    PairPDBond(lmp), ThrOMP(lmp, THR_PAIR), thread_sums(nullptr), nthread_sums(0),
    bonds_changed(true)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

PairPDBondOMP::~PairPDBondOMP()
{
  memory->destroy(thread_sums);
}

/* ----------------------------------------------------------------------
   the serial step with the two loops shared out: bonds by storing node, contact pairs by
   index. Per-node sums that the loops scatter besides forces (the next critical stretch
   of compat pmb, the intact volume of the damage law) go to per-thread arrays that are
   combined before end_step communicates them.
------------------------------------------------------------------------- */

void PairPDBondOMP::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // the threads count the nodes out of their contact slack themselves
  begin_step(false);

  const int nall = atom->nlocal + atom->nghost;
  const int nlocal = atom->nlocal;
  const int nthreads = comm->nthreads;
  const bool scan = contact != CONTACT_NONE && !contact_found_now;
  // one atomic word: the threads that have counted, plus kMovedFlag if one found a node
  // out of its slack (one word, so that no memory order between two is needed)
  constexpr int kMovedFlag = 1 << 20;
  int count_state = 0;
  // which per-node sum the loop scatters this step, and how it combines
  const bool max_sum = pmb_tracking;
  const bool add_sum = !compat_pmb && damage_beta > 0.0;
  double *const shared_sum = max_sum ? s0_new : (add_sum ? intact_now : nullptr);
  if (shared_sum && (bigint) (nthreads - 1) * nall > nthread_sums) {
    memory->destroy(thread_sums);
    nthread_sums = (bigint) (nthreads - 1) * atom->nmax;
    memory->create(thread_sums, nthread_sums, "pair:thread_sums");
  }

  grow_partner_rows(nthreads);
  LoopOutput total = serial_output();
  bigint nbreak = 0;
  tagint nonfinite = 0;
  if (bonds_changed || neighbor->ago == 0 || (int) thread_first.size() != nthreads + 1 ||
      thread_first[nthreads] != nlocal)
    split_nodes_by_bonds(nlocal, nthreads);

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, nlocal, nthreads);
    ifrom = thread_first[tid];
    ito = thread_first[tid + 1];
    ThrData *thr = fix->get_thr(tid);
    thr->timer(Timer::START);
    ev_setup_thr(eflag, vflag, nall, eatom, vatom, nullptr, thr);

    LoopOutput out = serial_output();
    out.f = thr->get_f();
    out.partner = partner_rows(tid);
    out.eatom = eflag_atom ? eatom + (bigint) tid * nall : nullptr;
    out.vatom = vflag_atom ? vatom + (bigint) tid * nall : nullptr;
    if (shared_sum && tid > 0) {
      double *mine = thread_sums + (bigint) (tid - 1) * nall;
      const double start = max_sum ? -DBL_MAX : 0.0;
      for (int i = 0; i < nall; i++) mine[i] = start;
      if (max_sum)
        out.s0next = mine;
      else
        out.intact = mine;
    }

    if (scan) {
      // each thread counts the local nodes fix nve/omp moves on it (the same split), the
      // first also the ghosts, which it writes in the forward communication: no thread pulls
      // lines that another core writes next
      int kfrom, kto, ktid;
      loop_setup_thr(kfrom, kto, ktid, nlocal, nthreads);
      bigint moved = count_contact_moved(kfrom, kto);
      if (tid == 0) moved += count_contact_moved(nlocal, nall);
      const int mine = 1 + (moved > 0 ? kMovedFlag : 0);
#if defined(_OPENMP)
#pragma omp atomic
#endif
      count_state += mine;
    }

    bond_loop(ifrom, ito, out);

    if (scan) {
      // every thread has counted long before its bonds are done: no barrier unless a
      // node moved out of its slack, when one thread finds its pairs again
      int seen = 0;
      do {
#if defined(_OPENMP)
#pragma omp atomic read
#endif
        seen = count_state;
      } while (seen % kMovedFlag < nthreads);
      if (seen >= kMovedFlag) {
#if defined(_OPENMP)
#pragma omp barrier
#pragma omp single
#endif
        refresh_contact_pairs();
      }
    }
    int kfrom, kto, ktid;
    loop_setup_thr(kfrom, kto, ktid, (int) contact_pairs.size(), nthreads);
    contact_loop(kfrom, kto, out);

#if defined(_OPENMP)
#pragma omp critical
#endif
    {
      eng_vdwl += out.eng;
      for (int k = 0; k < 6; k++) virial[k] += out.virial[k];
      nbreak += out.nbreak;
      if (out.nonfinite && !nonfinite) nonfinite = out.nonfinite;
    }

    if (shared_sum && nthreads > 1) {
#if defined(_OPENMP)
#pragma omp barrier
#pragma omp for
#endif
      for (int i = 0; i < nall; i++)
        for (int t = 0; t < nthreads - 1; t++) {
          const double v = thread_sums[(bigint) t * nall + i];
          if (max_sum)
            shared_sum[i] = MAX(shared_sum[i], v);
          else
            shared_sum[i] += v;
        }
    }
    thr->timer(Timer::PAIR);
    reduce_thr(this, eflag, vflag, thr);
  }

  total.nbreak = nbreak;
  total.nonfinite = nonfinite;
  bonds_changed = nbreak > 0;
  end_step(total);
}

// a node costs about as much as this many bonds besides its bonds (its chunks, its sums)
static constexpr double kNodeCostInBonds = 4.0;

void PairPDBondOMP::split_nodes_by_bonds(int nlocal, int nthreads)
{
  const int *nbond = family->nbond;
  double total = 0.0;
  for (int i = 0; i < nlocal; i++) total += nbond[i] + kNodeCostInBonds;
  thread_first.assign(nthreads + 1, nlocal);
  thread_first[0] = 0;
  double sum = 0.0;
  int t = 1;
  for (int i = 0; i < nlocal && t < nthreads; i++) {
    // thread t starts at the first node past its share
    while (t < nthreads && sum >= total * t / nthreads) thread_first[t++] = i;
    sum += nbond[i] + kNodeCostInBonds;
  }
}

double PairPDBondOMP::memory_usage()
{
  double bytes = memory_usage_thr();
  bytes += PairPDBond::memory_usage();
  bytes += (double) nthread_sums * sizeof(double);
  return bytes;
}
