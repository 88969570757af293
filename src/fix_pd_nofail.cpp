/* ----------------------------------------------------------------------
   PDFRAC: fix pd/nofail (the bond-family fix reads its group at every setup)
------------------------------------------------------------------------- */

#include "fix_pd_nofail.h"

#include "error.h"
#include "force.h"
#include "pair.h"
#include "pd_bond_model.h"

using namespace LAMMPS_NS;

FixPDNofail::FixPDNofail(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 3)
    error->all(FLERR,
               "Illegal fix pd/nofail command: expected 'fix ID group pd/nofail', "
               "got {} extra arguments",
               narg - 3);
}

void FixPDNofail::init()
{
  if (!dynamic_cast<pdfrac::PDBondModel *>(force->pair))
    error->all(FLERR, "Fix pd/nofail requires a PDFRAC pair style (pd/bond)");
}
