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
#include "pdfrac_compat.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputePDDamageAtom::ComputePDDamageAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), damage(nullptr), intact(nullptr), family(nullptr)
{
  if (narg != 3)
    error->all(FLERR,
               "Illegal compute pd/damage/atom command: expected 'compute ID group "
               "pd/damage/atom', got {} extra arguments",
               narg - 3);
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
  family = dynamic_cast<FixPDFamily *>(PDFRAC_COMPAT::fix_by_id(modify, "PD_FAMILY"));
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
  }

  family->node_damage(damage, intact);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (!(mask[i] & groupbit)) damage[i] = 0.0;
}

double ComputePDDamageAtom::memory_usage()
{
  return 2.0 * nmax * sizeof(double);
}
