/* ----------------------------------------------------------------------
   PDFRAC: compute pd/damage/atom
------------------------------------------------------------------------- */

#include "compute_pd_damage_atom.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_pd_family.h"
#include "memory.h"
#include "modify.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

ComputePDDamageAtom::ComputePDDamageAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), damage(nullptr), intact(nullptr), family(nullptr),
    bond_kind(-1)
{
  // compute ID group pd/damage/atom [bonds all|matrix|fiber]
  if (narg != 3 && !(narg == 5 && strcmp(arg[3], "bonds") == 0))
    error->all(FLERR,
               "Illegal compute pd/damage/atom command: expected 'compute ID group "
               "pd/damage/atom [bonds all|matrix|fiber]', got {} extra arguments",
               narg - 3);
  if (narg == 5) {
    if (strcmp(arg[4], "all") == 0)
      bond_kind = -1;
    else if (strcmp(arg[4], "matrix") == 0)
      bond_kind = pdfrac::PDBondModel::BOND_MATRIX;
    else if (strcmp(arg[4], "fiber") == 0)
      bond_kind = pdfrac::PDBondModel::BOND_FIBER;
    else
      error->all(FLERR, "Compute pd/damage/atom: unknown bonds '{}', expected all, matrix or fiber",
                 arg[4]);
  }
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputePDDamageAtom::~ComputePDDamageAtom()
{
  memory->destroy(damage);
  memory->destroy(intact);
}

void ComputePDDamageAtom::init()
{
  family = FixPDFamily::find(modify);
  if (!family)
    error->all(FLERR, "Compute pd/damage/atom requires a PDFRAC pair style (pd/bond) defined "
                      "before the run");
}

void ComputePDDamageAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(damage);
    memory->destroy(intact);
    nmax = atom->nmax;
    memory->create(damage, nmax, "pd/damage/atom:damage");
    memory->create(intact, nmax, "pd/damage/atom:intact");
    vector_atom = damage;
    since.reset();
  }

  // fiber damage of a model without fiber bonds would be zeros that look like data
  if (bond_kind == pdfrac::PDBondModel::BOND_FIBER && family->built() && !family->has_fibers())
    error->all(FLERR,
               "Compute pd/damage/atom {}: bonds fiber, but the families hold no fiber bonds "
               "(no lamina type, pair_coeff I I lamina ...)",
               id);
  family->node_damage(damage, intact, bond_kind, &since);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (!(mask[i] & groupbit)) damage[i] = 0.0;
}

double ComputePDDamageAtom::memory_usage()
{
  return 2.0 * nmax * sizeof(double);
}
