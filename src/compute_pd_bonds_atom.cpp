/* ----------------------------------------------------------------------
   PDFRAC: compute pd/bonds/atom
------------------------------------------------------------------------- */

#include "compute_pd_bonds_atom.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

ComputePDBondsAtom::ComputePDBondsAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), count(nullptr), family_count(false), family(nullptr)
{
  // compute ID group pd/bonds/atom [count stored|family]
  if (narg != 3 && !(narg == 5 && strcmp(arg[3], "count") == 0))
    error->all(FLERR,
               "Illegal compute pd/bonds/atom command: expected 'compute ID group "
               "pd/bonds/atom [count stored|family]', got {} extra arguments",
               narg - 3);
  if (narg == 5) {
    if (strcmp(arg[4], "stored") == 0)
      family_count = false;
    else if (strcmp(arg[4], "family") == 0)
      family_count = true;
    else
      error->all(FLERR, "Compute pd/bonds/atom: unknown count '{}', expected stored or family",
                 arg[4]);
  }
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputePDBondsAtom::~ComputePDBondsAtom()
{
  memory->destroy(count);
}

void ComputePDBondsAtom::init()
{
  family = FixPDFamily::find(modify);
  if (!family)
    error->all(FLERR, "Compute pd/bonds/atom requires a PDFRAC pair style (pd/bond or pd/lps) "
                      "defined before the run");
}

void ComputePDBondsAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(count);
    nmax = atom->nmax;
    memory->create(count, nmax, "pd/bonds/atom:count");
    vector_atom = count;
  }
  const int nlocal = atom->nlocal;
  // the rows exist from the first run's setup on
  if (!family->built())
    for (int i = 0; i < nlocal; i++) count[i] = 0.0;
  else if (family_count)
    count_family();
  else
    for (int i = 0; i < nlocal; i++) count[i] = family->nbond[i];
  const int *mask = atom->mask;
  for (int i = 0; i < nlocal; i++)
    if (!(mask[i] & groupbit)) count[i] = 0.0;
}

// each row's bonds counted on both of their nodes, ghost ends onto their owners
void ComputePDBondsAtom::count_family()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) count[i] = 0.0;
  // between runs the partners are atom IDs (and during one, those of the stencil's second
  // parts): their nodes are found among the local and ghost nodes, which the balance
  // command (its exchange of atoms) leaves without ghosts
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  bigint missing = 0;
  for (int i = 0; i < nlocal; i++) {
    const int n = family->nbond[i];
    count[i] += n;
    for (int b = 0; b < n; b++) {
      int j = (int) family->partner[i][b];
      if (family->holds_id(i, b)) {
        j = atom->map(family->partner[i][b]);
        if (j >= 0 && periodic) j = domain->closest_image(i, j);
      }
      if (j >= 0)
        count[j] += 1.0;
      else
        missing++;
    }
  }
  bigint missing_all = 0;
  MPI_Allreduce(&missing, &missing_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (missing_all)
    error->all(FLERR,
               "Compute pd/bonds/atom {}: count family needs the partner node of every bond on "
               "its rank, but {} partner nodes are missing (no ghost nodes, as inside the "
               "balance command); use count stored, which needs no partners, as a balance "
               "weight",
               id, missing_all);
  family->reverse_sum_array(count);
}

double ComputePDBondsAtom::memory_usage()
{
  return (double) nmax * sizeof(double);
}
