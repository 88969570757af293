/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond, stencil yes: the bonds between the nodes of one lattice in
   the stencil loop of core/lattice_stencil.h, the others in the row loop
------------------------------------------------------------------------- */

#include "pair_pd_bond.h"

#include "atom.h"
#include "comm.h"
#include "core/damage_law.h"
#include "domain.h"
#include "fix_pd_family.h"
#include "neighbor.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <unordered_map>

using namespace LAMMPS_NS;

// can this step's bonds go to the stencil: the law it holds, no per-atom energy or virial
// and no ledger events this step (the row loop tallies them), the table's entries as the
// bonds read them
bool PairPDBond::stencil_can_run() const
{
  const bool per_atom = eflag_atom || vflag_atom || (vflag_either && !vflag_global);
  return use_stencil && !compat_pmb && !per_atom && !track_broken && family->table_storage() &&
         step_law == &pdfrac::damage_law<pdfrac::CriticalStretch>() && (!graded || graded_table);
}

// do the rows hold the split of the last build or refresh (FixPDFamily::nfirst)
bool PairPDBond::stencil_rows_valid() const
{
  return stencil_built && family->partner_version() == stencil_partner_version &&
         family->geometry_version() == stencil_geometry_version &&
         coef_version == stencil_coef_version && atom->nlocal == stencil_nlocal &&
         atom->nlocal + atom->nghost == stencil_nall;
}

// where the row loop keeps each row's parts apart (nullptr: the rows are not split)
int *PairPDBond::stencil_row_split()
{
  return use_stencil && stencil_rows_valid() ? family->nfirst : nullptr;
}

// the stencils' bonds of this step, if they can take them: their forces added, those that
// broke removed from the rows' second parts, the row loop given the first parts
bool PairPDBond::stencil_step(LoopOutput &out)
{
  if (!use_stencil) return false;
  // what keeps the stencil out of a whole run is said once (the ledger asks for its events
  // from the run's first step on)
  std::string why;
  if (!family->table_storage())
    why = "the bonds are stored per bond (storage auto found too many geometries)";
  else if (graded && !graded_table)
    why = "the node volumes or horizons changed since the bonds were built";
  else if (track_broken)
    why = "compute pd/energy/ledger records every broken bond";
  if (!why.empty()) {
    if (!stencil_off_said && comm->me == 0)
      utils::logmesg(lmp, "pd/bond: stencil yes: every bond in the row loop this run: {}\n", why);
    stencil_off_said = true;
  }
  if (!why.empty() || !stencil_can_run()) {
    // the row loop reads every bond's partner
    family->keep_second_parts_as_ids(false);
    family->ensure_local();
    return false;
  }
  if (stencil_stale || !stencil_built || family->geometry_version() != stencil_geometry_version ||
      coef_version != stencil_coef_version)
    build_stencil();
  else if (neighbor->ago == 0 || !stencil_rows_valid())
    refresh_stencil();
  // the second parts are the stencil's: their partners need no new local indices at the
  // next reneighbourings (only the first parts are renumbered)
  family->keep_second_parts_as_ids(true);
  if (stencil_log_pending) log_stencil();
  int *nfirst = family->nfirst;
  for (size_t l = 0; l < stencils.size(); l++) {
    pdfrac::StencilStep step;
    stencils[l].run(atom->x[0], atom->f[0], coefs.data(), stencil_volumes[l], step, evflag != 0);
    if (eflag_global) out.eng += step.energy;
    if (vflag_global)
      for (int k = 0; k < 6; k++) out.virial[k] += step.virial[k];
    out.nbreak += step.nbreak;
    out.eng_broken += step.eng_broken;
    if (step.nonfinite >= 0 && !out.nonfinite)
      out.nonfinite = (std::int64_t) atom->tag[step.nonfinite];
    // the bonds that broke leave their rows (their second parts)
    const bool ids = family->second_parts_as_ids();
    for (const auto &p : step.broken) {
      const int i = p.first;
      const tagint *pj = family->partner[i];
      const tagint j = ids ? atom->tag[p.second] : (tagint) p.second;
      for (int b = nfirst[i]; b < family->nbond[i]; b++)
        if (pj[b] == j) {
          family->remove_bonds(i, &b, 1, &nfirst[i]);
          break;
        }
    }
  }
  out.end_of = nfirst;
  return true;
}

// a bond of a second part broke in a step of the rows alone: no longer a stencil's
void PairPDBond::stencil_forget(int i, int j)
{
  for (auto &s : stencils)
    if (s.forget(i, j)) return;
}

// the nodes as a stencil sees them: its lattice's candidates (the nodes of its volume), and
// (once for all) the reference positions where each node's image sits (x0 is the same for a
// node and its periodic images)
void PairPDBond::stencil_nodes(double volume, bool positions)
{
  const int nall = atom->nlocal + atom->nghost;
  const double *vfrac = atom->vfrac;
  stencil_candidate.resize(MAX(nall, 1));
  for (int i = 0; i < nall; i++) stencil_candidate[i] = vfrac[i] == volume ? 1 : 0;
  if (!positions) return;
  double **x = atom->x, **x0 = atom->x0;
  stencil_xref.resize(3 * (size_t) MAX(nall, 1));
  for (int i = 0; i < nall; i++)
    for (int d = 0; d < 3; d++) {
      double r = x0[i][d];
      if (domain->periodicity[d])
        r += domain->prd[d] * std::round((x[i][d] - x0[i][d]) / domain->prd[d]);
      stencil_xref[3 * (size_t) i + d] = r;
    }
}

void PairPDBond::stencil_seen()
{
  stencil_stale = false;
  stencil_partner_version = family->partner_version();
  stencil_geometry_version = family->geometry_version();
  stencil_coef_version = coef_version;
  stencil_nlocal = atom->nlocal;
  stencil_nall = atom->nlocal + atom->nghost;
}

void PairPDBond::build_stencil()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  // one lattice per node volume that a good share of the nodes have: a graded set's levels,
  // or all of a uniform set
  std::unordered_map<double, int> volumes;
  for (int i = 0; i < nlocal; i++) volumes[atom->vfrac[i]]++;
  std::vector<std::pair<int, double>> by_count;
  for (const auto &v : volumes)
    if (v.second >= kStencilMinNodes && (double) v.second >= kStencilMinShare * nlocal)
      by_count.emplace_back(-v.second, v.first);
  std::sort(by_count.begin(), by_count.end());
  if ((int) by_count.size() > kStencilMaxLattices) by_count.resize(kStencilMaxLattices);
  stencils.assign(by_count.size(), pdfrac::LatticeStencil());
  stencil_volumes.clear();
  // which bonds the stencils take: they go to the second parts of their rows, row by row
  // as a build marks them (a build visits each of its nodes' rows once, in turn)
  const int *nbond = family->nbond;
  int *nfirst = family->nfirst;
  for (int i = 0; i < nlocal; i++) nfirst[i] = nbond[i];
  int row = -1;
  std::vector<unsigned char> marks;
  auto flush = [&]() {
    if (row >= 0) family->partition_row(row, marks.data());
    row = -1;
  };
  for (size_t l = 0; l < by_count.size(); l++) {
    stencil_volumes.push_back(by_count[l].second);
    stencil_nodes(by_count[l].second, l == 0);
    stencils[l].build(nlocal, nall, stencil_xref.data(), stencil_candidate.data(), nbond,
                      family->partner, family->geometry_index(), coefs.data(), [&](int i, int b) {
                        if (i != row) {
                          flush();
                          row = i;
                          marks.assign(nbond[i], 0);
                        }
                        marks[b] = 1;
                      });
    flush();
  }
  stencil_built = true;
  stencil_seen();
}

// after reneighbouring: the same bonds, new indices (rows that are not split as they were,
// such as those of nodes that migrated, are all the row loop's)
void PairPDBond::refresh_stencil()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  int *nfirst = family->nfirst;
  bigint vacated = 0;
  for (size_t l = 0; l < stencils.size(); l++) {
    stencil_nodes(stencil_volumes[l], l == 0);
    vacated += stencils[l].refresh(nlocal, nall, stencil_xref.data(), stencil_candidate.data(),
                                   [nfirst](int i) { return nfirst[i] >= 0; });
  }
  for (int i = 0; i < nlocal; i++)
    if (nfirst[i] < 0) nfirst[i] = family->nbond[i];
  stencil_seen();
  // a stencil bond whose partner is not among the ghosts: the rows say why (a deleted node's
  // bonds are removed, one beyond the ghost cutoff is an error), then the stencils start anew
  bigint vacated_all = 0;
  MPI_Allreduce(&vacated, &vacated_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (vacated_all == 0) return;
  family->ensure_local();
  build_stencil();
}

// what the stencils took, once per run (all ranks build at a run's first step)
void PairPDBond::log_stencil()
{
  stencil_log_pending = false;
  bigint mine[2] = {0, 0};
  double mb = 0.0, spacing_min = 0.0;
  for (const auto &s : stencils) {
    mine[0] += s.bonds();
    mb += s.bytes() / 1048576.0;
    if (s.bonds() > 0 && (spacing_min == 0.0 || s.spacing() < spacing_min))
      spacing_min = s.spacing();
  }
  for (int i = 0; i < atom->nlocal; i++) mine[1] += family->nbond[i];
  bigint all[2] = {0, 0};
  MPI_Allreduce(mine, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  double mb_max = 0.0, lattices = (double) stencils.size(), lattices_max = 0.0;
  MPI_Allreduce(&mb, &mb_max, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&lattices, &lattices_max, 1, MPI_DOUBLE, MPI_MAX, world);
  if (spacing_min == 0.0) spacing_min = DBL_MAX;
  double finest = 0.0;
  MPI_Allreduce(&spacing_min, &finest, 1, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "pd/bond: stencil takes {} of {} bonds ({:.1f} %) on up to {} lattices per "
                   "processor (finest spacing {:.6g}), {:.1f} MB per processor at most, "
                   "kernel {}\n",
                   all[0], all[1], all[1] ? 100.0 * (double) all[0] / (double) all[1] : 0.0,
                   (int) lattices_max, finest == DBL_MAX ? 0.0 : finest, mb_max,
                   pdfrac::LatticeStencil().kernel_name());
}
