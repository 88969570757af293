/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond/omp
------------------------------------------------------------------------- */

#include "pair_pd_bond_omp.h"

#include "atom.h"
#include "comm.h"
#include "memory.h"
#include "neighbor.h"
#include "fix_pd_family.h"
#include "force.h"
#include "suffix.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cfloat>
#include <cstring>

#include "omp_compat.h"

using namespace LAMMPS_NS;

PairPDBondOMP::PairPDBondOMP(LAMMPS *lmp) :
    PairPDBond(lmp), ThrOMP(lmp, THR_PAIR), thread_sums(nullptr), nthread_sums(0),
    bonds_changed(true), ghosts_on_first(false), ghost_share(0.0), split_first(0), split_last(0),
    shared_nlocal(-1), ordered_version(-1), rows_ordered(false), local_contact_pairs(0)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

PairPDBondOMP::~PairPDBondOMP()
{
  memory->destroy(thread_sums);
}

/* ----------------------------------------------------------------------
   the serial step with the two loops shared out: bonds by storing node (with ghosts, by
   partner too: see share_bonds), contact pairs by index. Per-node sums that the loops
   scatter besides forces (the next critical stretch of compat pmb, the intact volume of
   the damage law) go to per-thread arrays that are combined before end_step communicates
   them.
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
      shared_nlocal != nlocal || family->partner_version() != ordered_version)
    share_bonds(nlocal, nthreads);
  if (ghosts_on_first) order_contact_pairs_local_first();
  // the threads' forces summed here, over local nodes only, when no other style adds to
  // the thread arrays; else by LAMMPS's OPENMP package (reduce_thr)
  const bool sum_here = ghosts_on_first && can_sum_forces_here();
  if ((int) broken_by_thread.size() < nthreads) broken_by_thread.resize(nthreads);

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

    if (!ghosts_on_first)
      bond_loop(ifrom, ito, out);
    else {
      broken_by_thread[tid].clear();
      out.broken_later = &broken_by_thread[tid];
      out.local_first = local_first.data();
      if (tid == 0) {
        // whole rows before and after the shared ones, then the bonds to ghosts of those:
        // partner rows zeroed before the first part, folded after the last
        out.fold_rows = false;
        bond_loop(0, split_first, out);
        out.zero_rows = false;
        bond_loop(split_last, nlocal, out);
        out.part = GHOST_PARTNERS;
        out.fold_rows = true;
        bond_loop(split_first, split_last, out);
      } else {
        out.part = LOCAL_PARTNERS;
        out.rows_first = lowest_written[tid];
        out.rows_last = highest_written[tid];
        bond_loop(ifrom, ito, out);
      }
      out.part = WHOLE_ROWS;
    }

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
        if (ghosts_on_first) {
          refresh_contact_pairs();
          order_contact_pairs_local_first();
        } else
          refresh_contact_pairs();
      }
    }
    if (!ghosts_on_first) {
      int kfrom, kto, ktid;
      loop_setup_thr(kfrom, kto, ktid, (int) contact_pairs.size(), nthreads);
      contact_loop(kfrom, kto, out);
    } else {
      // pairs of two local nodes shared, those with a ghost on the first thread
      int kfrom, kto, ktid;
      loop_setup_thr(kfrom, kto, ktid, local_contact_pairs, nthreads);
      contact_loop(kfrom, kto, out);
      if (tid == 0) contact_loop(local_contact_pairs, (int) contact_pairs.size(), out);
      if (tid > 0 && sum_here) {
        int lowest = lowest_written[tid], highest = highest_written[tid];
        for (int k = kfrom; k < kto; k++) {
          lowest = MIN(lowest, MIN(contact_pairs[k].i, contact_pairs[k].j));
          highest = MAX(highest, MAX(contact_pairs[k].i, contact_pairs[k].j) + 1);
        }
        lowest_written[tid] = lowest;
        highest_written[tid] = highest;
      }
    }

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
    if (sum_here) {
      // the other threads wrote local nodes from their lowest index on, no ghost: the
      // nodes from the lowest of them shared out evenly
#if defined(_OPENMP)
#pragma omp barrier
#endif
      int lowest = nlocal, highest = 0;
      for (int u = 1; u < nthreads; u++) {
        lowest = MIN(lowest, lowest_written[u]);
        highest = MAX(highest, highest_written[u]);
      }
      const int n = MAX(highest - lowest, 0);
      const int from = lowest + (int) ((bigint) n * tid / nthreads);
      const int to = lowest + (int) ((bigint) n * (tid + 1) / nthreads);
      double *const fsum = atom->f[0];
      for (int u = 1; u < nthreads; u++) {
        const double *const fu = fix->get_thr(u)->get_f()[0];
        const int kto = 3 * MIN(to, highest_written[u]);
        for (int k = 3 * MAX(from, lowest_written[u]); k < kto; k++) fsum[k] += fu[k];
      }
      thr->timer(Timer::COMM);
    } else
      reduce_thr(this, eflag, vflag, thr);
  }

  if (ghosts_on_first) remove_broken_bonds();
  // removed in the loop without keeping the rows' order
  if (!ghosts_on_first && nbreak > 0) rows_ordered = false;
  total.nbreak = nbreak;
  total.nonfinite = nonfinite;
  bonds_changed = nbreak > 0;
  end_step(total);
}

// a node costs about as much as this many bonds besides its bonds (its chunks, its sums);
// a ghost node's partner row (zeroed, folded) and contact scan a fraction of a bond
static constexpr double kNodeCostInBonds = 4.0;
static constexpr double kGhostRowCostInBonds = 0.5, kGhostScanCostInBonds = 0.4;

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
  ghosts_on_first = false;
  ghost_share = 0.0;
  split_first = split_last = nlocal;
}

/* ----------------------------------------------------------------------
   the bonds to ghost nodes on the first thread when that keeps the threads' shares
   within 10 % of even: the others share the bonds to local nodes of the rows
   [split_first, split_last), thread 0 takes the rows before and after whole and the bonds
   to ghosts of the shared rows. The window is the one with the most even shares, counting
   each visit of a row (a shared row is visited twice): rows with few bonds to ghosts
   are shared, rows with many kept whole.
------------------------------------------------------------------------- */

void PairPDBondOMP::share_bonds(int nlocal, int nthreads)
{
  split_nodes_by_bonds(nlocal, nthreads);
  shared_nlocal = nlocal;
  if (nthreads < 2 || atom->nghost == 0) return;
  if ((int) local_first.size() < nlocal) local_first.resize(nlocal);
  if (!rows_ordered || family->partner_version() != ordered_version || neighbor->ago == 0) {
    family->order_local_partners_first(local_first.data());
    ordered_version = family->partner_version();
    rows_ordered = true;
    // each row's local partners span, once per order (bonds only break until the next):
    // the shares after bonds broke need no pass over the bonds
    row_lowest.resize(nlocal);
    row_highest.resize(nlocal);
    for (int i = 0; i < nlocal; i++) {
      int lowest = i, highest = i + 1;
      for (int b = 0; b < local_first[i]; b++) {
        lowest = MIN(lowest, (int) family->partner[i][b]);
        highest = MAX(highest, (int) family->partner[i][b] + 1);
      }
      row_lowest[i] = lowest;
      row_highest[i] = highest;
    }
  }
  const int *nbond = family->nbond;
  auto visit = [](int bonds) { return bonds > 0 ? bonds + kNodeCostInBonds : 0.0; };
  // sums over rows [0, i): whole rows, their local and their ghost parts
  std::vector<double> whole(nlocal + 1, 0.0), local(nlocal + 1, 0.0), ghost(nlocal + 1, 0.0);
  for (int i = 0; i < nlocal; i++) {
    whole[i + 1] = whole[i] + visit(nbond[i]);
    local[i + 1] = local[i] + visit(local_first[i]);
    ghost[i + 1] = ghost[i] + visit(nbond[i] - local_first[i]);
  }
  if (ghost[nlocal] == 0.0) return;
  // the first thread also zeroes and folds the ghosts' partner rows, and counts them in the
  // contact scan
  const double ghost_rows =
      atom->nghost *
      (kGhostRowCostInBonds + (contact != CONTACT_NONE ? kGhostScanCostInBonds : 0.0));
  auto first_share = [&](int a1, int a2) {
    return whole[a1] + whole[nlocal] - whole[a2] + ghost[a2] - ghost[a1] + ghost_rows;
  };
  auto other_share = [&](int a1, int a2) { return (local[a2] - local[a1]) / (nthreads - 1); };
  // for each start the end where the shares cross (it moves forward with the start)
  double best = DBL_MAX;
  int best_first = 0, best_last = nlocal;
  int a2 = 0;
  for (int a1 = 0; a1 <= nlocal; a1++) {
    a2 = MAX(a2, a1);
    while (a2 < nlocal && other_share(a1, a2) < first_share(a1, a2)) a2++;
    for (int end = MAX(a1, a2 - 1); end <= a2; end++) {
      const double worst = MAX(first_share(a1, end), other_share(a1, end));
      if (worst < best) {
        best = worst;
        best_first = a1;
        best_last = end;
      }
    }
  }
  if (best > 1.10 * whole[nlocal] / nthreads) return;

  ghosts_on_first = true;
  split_first = best_first;
  split_last = best_last;
  ghost_share = (ghost[split_last] - ghost[split_first]) / best;
  const double local_total = local[split_last] - local[split_first];
  thread_first.assign(nthreads + 1, split_last);
  thread_first[0] = 0;
  thread_first[1] = split_first;
  int t = 2;
  for (int i = split_first; i < split_last && t < nthreads; i++)
    while (t < nthreads && local[i] - local[split_first] >= local_total * (t - 1) / (nthreads - 1))
      thread_first[t++] = i;
  // what each of the others writes: its rows and their local partners (bonds only break
  // until the next share)
  lowest_written.assign(nthreads, 0);
  highest_written.assign(nthreads, 0);
  for (int u = 1; u < nthreads; u++) {
    int lowest = thread_first[u], highest = thread_first[u + 1];
    for (int i = thread_first[u]; i < thread_first[u + 1]; i++) {
      lowest = MIN(lowest, row_lowest[i]);
      highest = MAX(highest, row_highest[i]);
    }
    lowest_written[u] = lowest;
    highest_written[u] = highest;
  }
}

// contact pairs of two local nodes first, then those with a ghost (the first thread's)
void PairPDBondOMP::order_contact_pairs_local_first()
{
  const int nlocal = atom->nlocal;
  contact_scratch.clear();
  size_t kept = 0;
  for (const auto &p : contact_pairs)
    if (p.i < nlocal && p.j < nlocal)
      contact_pairs[kept++] = p;
    else
      contact_scratch.push_back(p);
  local_contact_pairs = (int) kept;
  std::copy(contact_scratch.begin(), contact_scratch.end(), contact_pairs.begin() + kept);
}

// only this pair style writes the thread arrays, and nothing per atom: the forces can be
// summed without the ghosts (rRESPA sums the thread arrays itself)
bool PairPDBondOMP::can_sum_forces_here() const
{
  return force->pair == this && !force->bond && !force->angle && !force->dihedral &&
         !force->improper && !force->kspace && !eflag_atom && !vflag_atom &&
         !utils::strmatch(update->integrate_style, "^respa");
}

// the bonds broken in shared rows, removed once all threads are done with the rows
void PairPDBondOMP::remove_broken_bonds()
{
  std::vector<std::pair<int, int>> all;
  for (const auto &mine : broken_by_thread) all.insert(all.end(), mine.begin(), mine.end());
  if (all.empty()) return;
  std::sort(all.begin(), all.end());
  std::vector<int> bonds;
  for (size_t k = 0; k < all.size();) {
    const int i = all[k].first;
    bonds.clear();
    for (; k < all.size() && all[k].first == i; k++) bonds.push_back(all[k].second);
    family->remove_bonds(i, bonds.data(), (int) bonds.size(), &local_first[i]);
  }
}

void *PairPDBondOMP::extract(const char *str, int &dim)
{
  dim = 0;
  // how the threads share the bonds (tests, benchmarks)
  if (strcmp(str, "ghost_share") == 0) return (void *) &ghost_share;
  return PairPDBond::extract(str, dim);
}

double PairPDBondOMP::memory_usage()
{
  double bytes = memory_usage_thr();
  bytes += PairPDBond::memory_usage();
  bytes += (double) nthread_sums * sizeof(double);
  bytes += (double) (local_first.capacity() + row_lowest.capacity() + row_highest.capacity()) *
           sizeof(int);
  bytes += (double) contact_scratch.capacity() * sizeof(ContactPair);
  return bytes;
}
