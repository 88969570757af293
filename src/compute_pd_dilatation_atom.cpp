/* ----------------------------------------------------------------------
   PDFRAC: compute pd/dilatation/atom. The pair style's own array of the last force
   computation (pd/lps: theta_i = (d / m_i) sum_j omega |xi| e V_j w over the intact
   bonds), copied per node: the counterpart of LAMMPS's compute dilatation/atom for
   peri/lps, so that the two can be compared on the same input.
------------------------------------------------------------------------- */

#include "compute_pd_dilatation_atom.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair.h"
#include "pd_bond_model.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputePDDilatationAtom::ComputePDDilatationAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), dilatation(nullptr)
{
  if (narg != 3)
    error->all(FLERR,
               "Illegal compute pd/dilatation/atom command: expected 'compute ID group "
               "pd/dilatation/atom', got {} extra arguments",
               narg - 3);
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputePDDilatationAtom::~ComputePDDilatationAtom()
{
  memory->destroy(dilatation);
}

void ComputePDDilatationAtom::init()
{
  // (the pair's array exists after its first force computation)
  auto model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  if (!model || model->bond_based())
    error->all(FLERR,
               "Compute pd/dilatation/atom: pair style {} has no dilatation (it needs a "
               "state-based PDFRAC pair style such as pd/lps)",
               force->pair_style ? force->pair_style : "none");
}

void ComputePDDilatationAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(dilatation);
    nmax = atom->nmax;
    memory->create(dilatation, nmax, "pd/dilatation/atom:dilatation");
    vector_atom = dilatation;
  }
  int dim = 0;
  const double *theta = (const double *) force->pair->extract("theta", dim);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    dilatation[i] = (theta && (mask[i] & groupbit)) ? theta[i] : 0.0;
}

double ComputePDDilatationAtom::memory_usage()
{
  return (double) nmax * sizeof(double);
}
