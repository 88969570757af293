/* ----------------------------------------------------------------------
   PDFRAC: compute pd/energy/atom. W_i = 1/2 sum_j omega_ij w_ij V_j over intact bonds,
   omega = c s^2 |xi| / 2: the energy the pair style tallies per node, recomputed from
   the bonds so that it is available at any time, with or without energy tallies. A
   state-based pair style (pd/lps) gives its W_i itself (PDEnergyModel).
------------------------------------------------------------------------- */

#include "compute_pd_energy_atom.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_pd_family.h"
#include "force.h"
#include "memory.h"
#include "pair.h"
#include "pd_bond_force.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

ComputePDEnergyAtom::ComputePDEnergyAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), energy(nullptr), family(nullptr)
{
  if (narg != 3)
    error->all(FLERR,
               "Illegal compute pd/energy/atom command: expected 'compute ID group "
               "pd/energy/atom', got {} extra arguments",
               narg - 3);
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputePDEnergyAtom::~ComputePDEnergyAtom()
{
  memory->destroy(energy);
}

void ComputePDEnergyAtom::init()
{
  family = FixPDFamily::find(modify);
  auto model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  if (!family || !model)
    error->all(FLERR, "Compute pd/energy/atom requires a PDFRAC pair style (pd/bond) defined "
                      "before the run");
  // a state-based model gives W_i itself
  state_based = !model->bond_based();
  if (state_based && !dynamic_cast<pdfrac::PDEnergyModel *>(force->pair))
    error->all(FLERR, "Compute pd/energy/atom: pair style {} gives no energy per node",
               force->pair_style);
}

void ComputePDEnergyAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(energy);
    nmax = atom->nmax;
    memory->create(energy, nmax, "pd/energy/atom:energy");
    vector_atom = energy;
  }
  const int nlocal = atom->nlocal;
  auto model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  auto energy_model = dynamic_cast<pdfrac::PDEnergyModel *>(force->pair);
  if (state_based && energy_model) {
    if (!energy_model->node_energy_density(energy))
      for (int i = 0; i < nlocal; i++) energy[i] = 0.0;
  } else if (family->built() && model) {
    double **x = atom->x;
    const int *type = atom->type;
    // omega w / 2 = c w s^2 r0 / 4, times the other node's volume on each end
    family->sum_over_bonds(energy, [&](int i, int j, int b) {
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double r0 = family->r0(i, b);
      const double s = (sqrt(dx * dx + dy * dy + dz * dz) - r0) / r0;
      return 0.25 * pdfrac::bond_coefficient(*model, *family, type, i, j, b) * s * s * r0;
    });
  } else
    for (int i = 0; i < nlocal; i++) energy[i] = 0.0;
  const int *mask = atom->mask;
  for (int i = 0; i < nlocal; i++)
    if (!(mask[i] & groupbit)) energy[i] = 0.0;
}

double ComputePDEnergyAtom::memory_usage()
{
  return (double) nmax * sizeof(double);
}
