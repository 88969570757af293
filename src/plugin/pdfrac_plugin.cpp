/* PDFRAC as a LAMMPS plugin, the styles' half (pdfrac_styles.so): registers the package's
   styles with the host. pdfracplugin.so (pdfrac_plugin_loader.cpp) loads it once it has
   checked that the host is the LAMMPS version these styles were compiled for. */

#include "lammpsplugin.h"
#include "version.h"

#include "compute_pd_bonds.h"
#include "compute_pd_bonds_atom.h"
#include "compute_pd_cracktip.h"
#include "compute_pd_jintegral.h"
#include "compute_pd_damage_atom.h"
#include "compute_pd_dilatation_atom.h"
#include "compute_pd_energy_atom.h"
#include "fix_pd_family.h"
#include "fix_pd_fiber.h"
#include "fix_pd_nofail.h"
#include "fix_pd_precrack.h"
#include "fix_pd_projectile.h"
#include "pair_pd_bond.h"
#include "pair_pd_lps.h"
#include "pd_graded.h"

using namespace LAMMPS_NS;

namespace {
Pair *make_pair_pd_bond(LAMMPS *lmp)
{
  return new PairPDBond(lmp);
}

Pair *make_pair_pd_lps(LAMMPS *lmp)
{
  return new PairPDLPS(lmp);
}

Command *make_pd_graded(LAMMPS *lmp)
{
  return new PDGraded(lmp);
}

template <class Style> Fix *make_fix(LAMMPS *lmp, int narg, char **arg)
{
  return new Style(lmp, narg, arg);
}

template <class Style> Compute *make_compute(LAMMPS *lmp, int narg, char **arg)
{
  return new Style(lmp, narg, arg);
}

void register_style(lammpsplugin_regfunc reg, void *lmp, void *handle, const char *kind,
                    const char *name, const char *info, lammpsplugin_factory1 *v1,
                    lammpsplugin_factory2 *v2)
{
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.style = kind;
  plugin.name = name;
  plugin.info = info;
  plugin.author = "PDFRAC developers";
  if (v1)
    plugin.creator.v1 = v1;
  else
    plugin.creator.v2 = v2;
  plugin.handle = handle;
  (*reg)(&plugin, lmp);
}
}    // namespace

extern "C" __attribute__((visibility("default"))) void
pdfrac_register_styles(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  register_style(reg, lmp, handle, "pair", "pd/bond", "PDFRAC bond-based peridynamics",
                 (lammpsplugin_factory1 *) &make_pair_pd_bond, nullptr);
  register_style(reg, lmp, handle, "pair", "pd/lps", "PDFRAC state-based linear peridynamic solid",
                 (lammpsplugin_factory1 *) &make_pair_pd_lps, nullptr);
  register_style(reg, lmp, handle, "fix", "PD_FAMILY", "PDFRAC bond families (internal)", nullptr,
                 (lammpsplugin_factory2 *) &make_fix<FixPDFamily>);
  register_style(reg, lmp, handle, "fix", "pd/precrack", "PDFRAC pre-cracks", nullptr,
                 (lammpsplugin_factory2 *) &make_fix<FixPDPrecrack>);
  register_style(reg, lmp, handle, "fix", "pd/fiber", "PDFRAC lamina fiber angle of a group",
                 nullptr, (lammpsplugin_factory2 *) &make_fix<FixPDFiber>);
  register_style(reg, lmp, handle, "fix", "pd/nofail", "PDFRAC no-fail zones", nullptr,
                 (lammpsplugin_factory2 *) &make_fix<FixPDNofail>);
  register_style(reg, lmp, handle, "fix", "pd/projectile", "PDFRAC rigid spherical projectile",
                 nullptr, (lammpsplugin_factory2 *) &make_fix<FixPDProjectile>);
  register_style(reg, lmp, handle, "compute", "pd/damage/atom", "PDFRAC damage per node", nullptr,
                 (lammpsplugin_factory2 *) &make_compute<ComputePDDamageAtom>);
  register_style(reg, lmp, handle, "compute", "pd/dilatation/atom",
                 "PDFRAC dilatation per node (state-based pair styles)", nullptr,
                 (lammpsplugin_factory2 *) &make_compute<ComputePDDilatationAtom>);
  register_style(reg, lmp, handle, "compute", "pd/energy/atom", "PDFRAC strain energy density",
                 nullptr, (lammpsplugin_factory2 *) &make_compute<ComputePDEnergyAtom>);
  register_style(reg, lmp, handle, "compute", "pd/bonds", "PDFRAC bond counts", nullptr,
                 (lammpsplugin_factory2 *) &make_compute<ComputePDBonds>);
  register_style(reg, lmp, handle, "compute", "pd/bonds/atom", "PDFRAC intact bonds per node",
                 nullptr, (lammpsplugin_factory2 *) &make_compute<ComputePDBondsAtom>);
  register_style(reg, lmp, handle, "compute", "pd/cracktip", "PDFRAC crack tips", nullptr,
                 (lammpsplugin_factory2 *) &make_compute<ComputePDCrackTip>);
  register_style(reg, lmp, handle, "compute", "pd/jintegral", "PDFRAC peridynamic J-integral",
                 nullptr, (lammpsplugin_factory2 *) &make_compute<ComputePDJIntegral>);
  register_style(reg, lmp, handle, "command", "pd/graded", "PDFRAC graded node sets",
                 (lammpsplugin_factory1 *) &make_pd_graded, nullptr);
}
