/* ----------------------------------------------------------------------
   PDFRAC: compute pd/bonds: [1] bonds, [2] broken bonds, [3] broken fraction,
   [4] stable time step of the intact bonds. Each costs a pass over the bonds, so it is
   done only on the steps that ask for it.
------------------------------------------------------------------------- */

#include "compute_pd_bonds.h"

#include "atom.h"
#include "error.h"
#include "fix_pd_family.h"
#include "force.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "modify.h"
#include "pdfrac_compat.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputePDBonds::ComputePDBonds(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), family(nullptr)
{
  if (narg != 3)
    error->all(FLERR,
               "Illegal compute pd/bonds command: expected 'compute ID group pd/bonds', "
               "got {} extra arguments",
               narg - 3);
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  vector = values;
  values[0] = values[1] = values[2] = values[3] = 0.0;
}

void ComputePDBonds::init()
{
  family = FixPDFamily::find(modify);
  if (!family)
    error->all(FLERR, "Compute pd/bonds requires a PDFRAC pair style (pd/bond) defined "
                      "before the run");
}

void ComputePDBonds::compute_vector()
{
  invoked_vector = update->ntimestep;
  values[0] = family->compute_vector(0);
  values[1] = family->compute_vector(1);
  values[2] = values[0] > 0.0 ? values[1] / values[0] : 0.0;
  // the bound grows as bonds break: recomputed from the intact bonds when asked
  auto model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  values[3] = model ? model->stable_timestep(true) : 0.0;
}
