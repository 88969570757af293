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
using pdfrac::DamageRaisedCriticalStretch;

// the keywords of pair_style pd/bond, in the order the unknown-keyword error lists them
static const char *const kKeywords[] = {"model",   "thickness", "volume",  "kernel",   "contact",
                                        "surface", "damage",    "storage", "unstable", "compat"};

// one keyword of pair_style pd/bond and its value(s) at arg[iarg]: the number of arguments
// used
int PairPDBond::parse_setting(const std::string &key, int iarg, int narg, char **arg)
{
  const std::string cmd = "Pair style pd/bond";
  if (iarg + 2 > narg) error->all(FLERR, "Pair style pd/bond: keyword '{}' needs a value", key);
  const std::string val = arg[iarg + 1];
  if (key == "model") {
    if (val == "plane/stress")
      model = pdfrac::Model::PlaneStress;
    else if (val == "plane/strain")
      model = pdfrac::Model::PlaneStrain;
    else if (val == "3d")
      model = pdfrac::Model::ThreeD;
    else
      error->all(FLERR,
                 "Pair style pd/bond: unknown model '{}', expected plane/stress, "
                 "plane/strain or 3d",
                 val);
    model_set = true;
  } else if (key == "thickness") {
    thickness = pdfrac::finite_numeric(FLERR, arg[iarg + 1], lmp, cmd, "thickness");
    if (!(thickness > 0.0))
      error->all(FLERR, "Pair style pd/bond: thickness must be > 0, got {}", val);
    thickness_set = true;
  } else if (key == "volume") {
    if (!pdfrac::parse_volume_rule(val, volume_rule))
      error->all(FLERR,
                 "Pair style pd/bond: unknown volume rule '{}', expected full, hhb, paac or pmb",
                 val);
    volume_set = true;
  } else if (key == "kernel") {
    kernel = pdfrac::find_kernel(val);
    if (!kernel) {
      std::string names;
      for (const auto &n : pdfrac::kernel_names()) names += (names.empty() ? "" : ", ") + n;
      error->all(FLERR, "Pair style pd/bond: unknown kernel '{}', expected one of: {}", val, names);
    }
  } else if (key == "surface") {
    if (val == "energy")
      surface = true;
    else if (val == "none")
      surface = false;
    else
      error->all(FLERR,
                 "Pair style pd/bond: unknown surface correction '{}', expected energy or none",
                 val);
  } else if (key == "storage") {
    if (val == "auto")
      storage = STORAGE_AUTO;
    else if (val == "table")
      storage = STORAGE_TABLE;
    else if (val == "bond")
      storage = STORAGE_BOND;
    else
      error->all(FLERR, "Pair style pd/bond: unknown storage '{}', expected auto, table or bond",
                 val);
  } else if (key == "damage") {
    return parse_damage(iarg, narg, arg);
  } else if (key == "unstable") {
    if (val == "error")
      unstable_warn = false;
    else if (val == "warn")
      unstable_warn = true;
    else
      error->all(FLERR, "Pair style pd/bond: unknown unstable action '{}', expected error or warn",
                 val);
  } else if (key == "contact") {
    // contact none | pmb | <law> <coefficients> (core/contact_law.h)
    contact_set = true;
    if (val == "none") {
      set_contact_law(nullptr);
    } else {
      if (!pdfrac::find_contact_law(val))
        error->all(FLERR, "Pair style pd/bond: unknown contact law '{}', expected none, {}", val,
                   pdfrac::contact_law_list(true));
      const int used =
          pdfrac::parse_contact_law(FLERR, lmp, cmd, key, iarg + 1, narg, arg, true, contact_law);
      set_contact_law(contact_law.law);
      return 1 + used;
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

// damage <law> <values>, or damage beta phi_c (the law raised, as before the laws had names):
// the number of arguments used. The law's values and their ranges are its params()
int PairPDBond::parse_damage(int iarg, int narg, char **arg)
{
  const std::string cmd = "Pair style pd/bond";
  const std::string first = arg[iarg + 1];
  const pdfrac::DamageLaw *law = pdfrac::find_damage_law(first);
  const bool unnamed = !law && utils::is_double(first);
  if (unnamed) law = &pdfrac::damage_law<DamageRaisedCriticalStretch>();
  if (!law) {
    std::string names;
    for (const auto &n : pdfrac::damage_law_names()) names += (names.empty() ? "" : ", ") + n;
    error->all(FLERR, "Pair style pd/bond: unknown damage law '{}', expected one of: {}", first,
               names);
  }
  const std::string what = unnamed ? "damage" : fmt::format("damage {}", law->name);
  const int np = law->nparams;
  const char *given[pdfrac::kMaxDamageParams] = {nullptr, nullptr, nullptr, nullptr};
  int at = unnamed ? iarg + 1 : iarg + 2;
  if (!law->labelled) {
    if (at + np > narg)
      error->all(FLERR, "Pair style pd/bond: keyword '{}' needs {} values: {}", what, np,
                 law->usage());
    for (int k = 0; k < np; k++) given[k] = arg[at++];
  } else {
    // label value pairs in any order, up to the first word that is none of the labels
    while (at < narg) {
      int k = 0;
      while (k < np && std::string(arg[at]) != law->params[k].label) k++;
      if (k == np) break;
      if (given[k])
        error->all(FLERR, "Pair style pd/bond: {} {} is given twice", what, law->params[k].label);
      if (at + 1 >= narg)
        error->all(FLERR, "Pair style pd/bond: {} {} needs a value ({})", what,
                   law->params[k].label, law->params[k].meaning);
      given[k] = arg[at + 1];
      at += 2;
    }
    for (int k = 0; k < np; k++)
      if (!given[k])
        error->all(FLERR, "Pair style pd/bond: keyword '{}' needs {} ({} missing)", what,
                   law->usage(), law->params[k].label);
  }
  double values[pdfrac::kMaxDamageParams] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < np; k++) {
    const pdfrac::DamageParam &p = law->params[k];
    const std::string name = what + " " + p.label;
    const std::string expected = pdfrac::damage_value_expected(p);
    if (!utils::is_double(given[k]))
      error->all(FLERR, "Pair style pd/bond: {} must be {}, got {}", name,
                 p.integer ? expected : "a number " + expected, given[k]);
    values[k] = pdfrac::finite_numeric(FLERR, given[k], lmp, cmd, name);
    if (!pdfrac::damage_value_ok(p, values[k]))
      error->all(FLERR, "Pair style pd/bond: {} must be {}, got {}", name, expected, given[k]);
  }
  damage_law = law;
  std::copy(values, values + pdfrac::kMaxDamageParams, damage_values);
  return at - iarg;
}

// the law the loop runs without compat pmb: Silling's if the values make the law that
const pdfrac::DamageLaw *PairPDBond::plain_damage_law() const
{
  return damage_law->plain(damage_values) ? &pdfrac::damage_law<CriticalStretch>() : damage_law;
}

/* ----------------------------------------------------------------------
   pair_style pd/bond keyword value ...
------------------------------------------------------------------------- */

void PairPDBond::settings(int narg, char **arg)
{
  // bonds keep the weights of the settings they were built with
  auto existing = FixPDFamily::find(modify);
  const bool was_built = existing && existing->built();
  const auto old_model = model;
  const auto old_kernel = kernel;
  const auto old_rule = volume_rule;
  const double old_thickness = thickness;
  const bool old_surface = surface;
  const int old_storage = storage;

  // every pair_style command starts from the defaults
  model = domain->dimension == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
  kernel = pdfrac::find_kernel("constant");
  volume_rule = pdfrac::VolumeRule::HHB;
  thickness = 1.0;
  compat_pmb = model_set = volume_set = thickness_set = contact_set = false;
  set_contact_law(nullptr);
  surface = false;
  storage = STORAGE_AUTO;
  damage_law = &pdfrac::damage_law<CriticalStretch>();
  std::fill(damage_values, damage_values + pdfrac::kMaxDamageParams, 0.0);
  unstable_warn = false;

  int iarg = 0;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (std::find(std::begin(kKeywords), std::end(kKeywords), key) == std::end(kKeywords)) {
      std::string expected;
      const int n = (int) (sizeof(kKeywords) / sizeof(kKeywords[0]));
      for (int k = 0; k < n; k++)
        expected += std::string(k == 0 ? "" : (k == n - 1 ? " or " : ", ")) + kKeywords[k];
      error->all(FLERR, "Pair style pd/bond: unknown keyword '{}', expected {}", key, expected);
    }
    iarg += parse_setting(key, iarg, narg, arg);
  }

  check_model_fits_dimension();
  if (volume_rule == pdfrac::VolumeRule::PAAC && domain->dimension != 2)
    error->all(FLERR, "Pair style pd/bond: volume paac is for 2D grids only");
  if (compat_pmb) {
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

  if (was_built && (model != old_model || kernel != old_kernel || volume_rule != old_rule ||
                    thickness != old_thickness || surface != old_surface || storage != old_storage))
    error->all(
        FLERR,
        "Pair style pd/bond: model, kernel, volume rule, thickness, surface and storage cannot "
        "change after the bond families were built (use 'pair_style none' first to discard "
        "them and build new ones)");

  // the families exist from now on, so thermo and variables can refer to PD_FAMILY
  // (before a box exists, init_style creates it)
  if (!existing && families_were_built && comm->me == 0)
    utils::logmesg(lmp,
                   "pd/bond: fix {} was removed: new bond families will be built from the "
                   "positions at the next run\n",
                   FixPDFamily::family_id());
  if (!existing) families_were_built = false;
  if (domain->box_exist && !pdfrac::compat::fix_by_id(modify, FixPDFamily::family_id()))
    modify->add_fix(fmt::format("{} all PD_FAMILY", FixPDFamily::family_id()));
}
