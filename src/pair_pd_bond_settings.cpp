/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond, its keywords (pair_style pd/bond keyword value ...)
------------------------------------------------------------------------- */

#include "pair_pd_bond.h"

#include "comm.h"
#include "core/cell_overlap.h"
#include "core/damage_law.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "modify.h"
#include "pdfrac_compat.h"
#include "pdfrac_contact.h"
#include "pdfrac_parse.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

using namespace LAMMPS_NS;
using pdfrac::CriticalStretch;

// the keywords of pair_style pd/bond, in the order the unknown-keyword error lists them
std::vector<std::string> PairPDBond::setting_keywords() const
{
  return {"model",   "thickness", "volume", "kernel",   "contact", "surface", "damage",
          "storage", "unstable",  "compat", "horizons", "patch",   "stencil"};
}

void PairPDBond::reset_settings()
{
  PairPD::reset_settings();
  kernel = pdfrac::find_kernel("constant");
  compat_pmb = false;
  use_stencil = false;
}

// the kernel of the families' weights is part of what they were built with
std::vector<double> PairPDBond::build_settings() const
{
  std::vector<double> v = PairPD::build_settings();
  const auto names = pdfrac::kernel_names();
  for (size_t k = 0; k < names.size(); k++)
    if (names[k] == kernel->name) v.push_back((double) k);
  return v;
}

// the keywords of pd/bond alone (kernel, compat, stencil); the others are PairPD's
int PairPDBond::parse_setting(const std::string &key, int iarg, int narg, char **arg)
{
  if (key != "kernel" && key != "compat" && key != "stencil")
    return PairPD::parse_setting(key, iarg, narg, arg);
  if (iarg + 2 > narg) error->all(FLERR, "Pair style pd/bond: keyword '{}' needs a value", key);
  const std::string val = arg[iarg + 1];
  if (key == "stencil") {
    if (val == "yes")
      use_stencil = true;
    else if (val == "no")
      use_stencil = false;
    else
      error->all(FLERR, "Pair style pd/bond: stencil '{}', expected yes or no", val);
  } else if (key == "kernel") {
    kernel = pdfrac::find_kernel(val);
    if (!kernel) {
      std::string names;
      for (const auto &n : pdfrac::kernel_names()) names += (names.empty() ? "" : ", ") + n;
      error->all(FLERR, "Pair style pd/bond: unknown kernel '{}', expected one of: {}", val, names);
    }
  } else {
    if (val == "pmb")
      compat_pmb = true;
    else if (val == "none")
      compat_pmb = false;
    else
      error->all(FLERR, "Pair style pd/bond: unknown compat mode '{}', expected pmb or none", val);
  }
  return 2;
}

// compat pmb: peri/pmb's volume rule, kernel, damage law and contact
void PairPDBond::check_settings()
{
  if (use_stencil && !stencil_supported())
    error->all(FLERR, "Pair style pd/bond/omp: stencil yes is not available with threads; use "
                      "pair_style pd/bond");
  if (use_stencil && plain_damage_law() != &pdfrac::damage_law<CriticalStretch>())
    error->all(FLERR,
               "Pair style pd/bond: stencil yes is for Silling's critical stretch "
               "(damage critical), not damage {}",
               plain_damage_law()->name ? plain_damage_law()->name : "of this model");
  if (use_stencil && storage == STORAGE_BOND)
    error->all(FLERR, "Pair style pd/bond: stencil yes reads the bonds' table: use storage "
                      "table or auto, not bond");
  if (use_stencil && compat_pmb)
    error->all(FLERR, "Pair style pd/bond: stencil yes is for Silling's critical stretch, not "
                      "compat pmb (peri/pmb's damage law)");
  if (!compat_pmb) return;
  if (volume_set && volume_rule != pdfrac::VolumeRule::PMB)
    error->all(FLERR, "Pair style pd/bond: compat pmb uses volume pmb, not {}",
               pdfrac::volume_rule_name(volume_rule));
  if (std::string(kernel->name) != "constant")
    error->all(FLERR, "Pair style pd/bond: compat pmb uses the constant kernel, not {}",
               kernel->name);
  if (plain_damage_law() != &pdfrac::damage_law<CriticalStretch>())
    error->all(FLERR, "Pair style pd/bond: compat pmb has its own damage law (alpha in "
                      "pair_coeff raw), not 'damage'");
  volume_rule = pdfrac::VolumeRule::PMB;
  // peri/pmb always has its short-range contact forces
  if (!contact_set) set_contact_law(pdfrac::find_contact_law(pdfrac::PmbContact::name()));
}
