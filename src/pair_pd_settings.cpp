/* ----------------------------------------------------------------------
   PDFRAC: the keywords every PD pair style shares (pair_style pd/xxx keyword value ...),
   the damage law's and its restart block
------------------------------------------------------------------------- */

#include "pair_pd.h"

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
#include <cstring>
#include <iterator>
#include <string>

using namespace LAMMPS_NS;
using pdfrac::CriticalStretch;
using pdfrac::DamageRaisedCriticalStretch;

// the shared keywords, in the order the unknown-keyword error lists them (a leaf inserts
// its own)
std::vector<std::string> PairPD::setting_keywords() const
{
  return {"model",  "thickness", "volume",   "contact",  "surface",
          "damage", "storage",   "unstable", "horizons", "patch"};
}

// every pair_style command starts from the defaults
void PairPD::reset_settings()
{
  model = domain->dimension == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
  volume_rule = pdfrac::VolumeRule::HHB;
  thickness = 1.0;
  model_set = volume_set = thickness_set = contact_set = false;
  set_contact_law(nullptr);
  surface = false;
  storage = STORAGE_AUTO;
  damage_law = &pdfrac::damage_law<CriticalStretch>();
  std::fill(damage_values, damage_values + pdfrac::kMaxDamageParams, 0.0);
  unstable_warn = false;
  horizon_rule = pdfrac::HorizonRule::Mean;
  patch_graded = true;
}

// what the bonds of built families were made with
std::vector<double> PairPD::build_settings() const
{
  return {(double) static_cast<int>(model),
          (double) static_cast<int>(volume_rule),
          thickness,
          surface ? 1.0 : 0.0,
          (double) storage,
          (double) static_cast<int>(horizon_rule),
          patch_graded ? 1.0 : 0.0};
}

// one keyword and its value(s) at arg[iarg]: the number of arguments used
int PairPD::parse_setting(const std::string &key, int iarg, int narg, char **arg)
{
  const std::string cmd = std::string("Pair style ") + style;
  if (iarg + 2 > narg) error->all(FLERR, "Pair style {}: keyword '{}' needs a value", style, key);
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
                 "Pair style {}: unknown model '{}', expected plane/stress, "
                 "plane/strain or 3d",
                 style, val);
    model_set = true;
  } else if (key == "thickness") {
    thickness = pdfrac::finite_numeric(FLERR, arg[iarg + 1], lmp, cmd, "thickness");
    if (!(thickness > 0.0))
      error->all(FLERR, "Pair style {}: thickness must be > 0, got {}", style, val);
    thickness_set = true;
  } else if (key == "volume") {
    if (!pdfrac::parse_volume_rule(val, volume_rule))
      error->all(FLERR, "Pair style {}: unknown volume rule '{}', expected full, hhb, paac or pmb",
                 style, val);
    volume_set = true;
  } else if (key == "surface") {
    if (val == "energy")
      surface = true;
    else if (val == "none")
      surface = false;
    else
      error->all(FLERR, "Pair style {}: unknown surface correction '{}', expected energy or none",
                 style, val);
  } else if (key == "storage") {
    if (val == "auto")
      storage = STORAGE_AUTO;
    else if (val == "table")
      storage = STORAGE_TABLE;
    else if (val == "bond")
      storage = STORAGE_BOND;
    else
      error->all(FLERR, "Pair style {}: unknown storage '{}', expected auto, table or bond", style,
                 val);
  } else if (key == "horizons" || key == "patch") {
    parse_graded_setting(key, val);
  } else if (key == "damage") {
    return parse_damage(iarg, narg, arg);
  } else if (key == "unstable") {
    if (val == "error")
      unstable_warn = false;
    else if (val == "warn")
      unstable_warn = true;
    else
      error->all(FLERR, "Pair style {}: unknown unstable action '{}', expected error or warn",
                 style, val);
  } else if (key == "contact") {
    // contact none | pmb | <law> <coefficients> (core/contact_law.h)
    contact_set = true;
    if (val == "none") {
      set_contact_law(nullptr);
    } else {
      if (!pdfrac::find_contact_law(val))
        error->all(FLERR, "Pair style {}: unknown contact law '{}', expected none, {}", style, val,
                   pdfrac::contact_law_list(true));
      const int used =
          pdfrac::parse_contact_law(FLERR, lmp, cmd, key, iarg + 1, narg, arg, true, contact_law);
      set_contact_law(contact_law.law);
      return 1 + used;
    }
  } else
    error->all(FLERR, "Pair style {}: keyword '{}' is listed but not parsed", style, key);
  return 2;
}

// damage <law> <values>, or damage beta phi_c (the law raised, as before the laws had names):
// the number of arguments used. The law's values and their ranges are its params()
int PairPD::parse_damage(int iarg, int narg, char **arg)
{
  const std::string cmd = std::string("Pair style ") + style;
  const std::string first = arg[iarg + 1];
  const pdfrac::DamageLaw *law = pdfrac::find_damage_law(first);
  const bool unnamed = !law && utils::is_double(first);
  if (unnamed) law = &pdfrac::damage_law<DamageRaisedCriticalStretch>();
  if (!law) {
    std::string names;
    for (const auto &n : pdfrac::damage_law_names()) names += (names.empty() ? "" : ", ") + n;
    error->all(FLERR, "Pair style {}: unknown damage law '{}', expected one of: {}", style, first,
               names);
  }
  const std::string what = unnamed ? "damage" : fmt::format("damage {}", law->name);
  const int np = law->nparams;
  const char *given[pdfrac::kMaxDamageParams] = {nullptr, nullptr, nullptr, nullptr};
  int at = unnamed ? iarg + 1 : iarg + 2;
  if (!law->labelled) {
    if (at + np > narg)
      error->all(FLERR, "Pair style {}: keyword '{}' needs {} values: {}", style, what, np,
                 law->usage());
    for (int k = 0; k < np; k++) given[k] = arg[at++];
  } else {
    // label value pairs in any order, up to the first word that is none of the labels
    while (at < narg) {
      int k = 0;
      while (k < np && std::string(arg[at]) != law->params[k].label) k++;
      if (k == np) break;
      if (given[k])
        error->all(FLERR, "Pair style {}: {} {} is given twice", style, what, law->params[k].label);
      if (at + 1 >= narg)
        error->all(FLERR, "Pair style {}: {} {} needs a value ({})", style, what,
                   law->params[k].label, law->params[k].meaning);
      given[k] = arg[at + 1];
      at += 2;
    }
    for (int k = 0; k < np; k++)
      if (!given[k])
        error->all(FLERR, "Pair style {}: keyword '{}' needs {} ({} missing)", style, what,
                   law->usage(), law->params[k].label);
  }
  double values[pdfrac::kMaxDamageParams] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < np; k++) {
    const pdfrac::DamageParam &p = law->params[k];
    const std::string name = what + " " + p.label;
    const std::string expected = pdfrac::damage_value_expected(p);
    if (!utils::is_double(given[k]))
      error->all(FLERR, "Pair style {}: {} must be {}, got {}", style, name,
                 p.integer ? expected : "a number " + expected, given[k]);
    values[k] = pdfrac::finite_numeric(FLERR, given[k], lmp, cmd, name);
    if (!pdfrac::damage_value_ok(p, values[k]))
      error->all(FLERR, "Pair style {}: {} must be {}, got {}", style, name, expected, given[k]);
  }
  damage_law = law;
  std::copy(values, values + pdfrac::kMaxDamageParams, damage_values);
  return at - iarg;
}

// the law the loop runs without compat pmb: Silling's if the values make the law that
const pdfrac::DamageLaw *PairPD::plain_damage_law() const
{
  return damage_law->plain(damage_values) ? &pdfrac::damage_law<CriticalStretch>() : damage_law;
}

/* ----------------------------------------------------------------------
   pair_style pd/xxx keyword value ...
------------------------------------------------------------------------- */

void PairPD::settings(int narg, char **arg)
{
  // bonds keep the weights of the settings they were built with
  auto existing = FixPDFamily::find(modify);
  const bool was_built = existing && existing->built();
  const std::vector<double> before = build_settings();
  reset_settings();

  const std::vector<std::string> keywords = setting_keywords();
  int iarg = 0;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (std::find(keywords.begin(), keywords.end(), key) == keywords.end()) {
      std::string expected;
      const int n = (int) keywords.size();
      for (int k = 0; k < n; k++)
        expected += std::string(k == 0 ? "" : (k == n - 1 ? " or " : ", ")) + keywords[k];
      error->all(FLERR, "Pair style {}: unknown keyword '{}', expected {}", style, key, expected);
    }
    iarg += parse_setting(key, iarg, narg, arg);
  }

  check_model_fits_dimension();
  if (volume_rule == pdfrac::VolumeRule::PAAC && domain->dimension != 2)
    error->all(FLERR, "Pair style {}: volume paac is for 2D grids only", style);
  check_settings();

  if (was_built && build_settings() != before)
    error->all(FLERR,
               "Pair style {}: {} cannot change after the bond families were built (use "
               "'pair_style none' first to discard them and build new ones)",
               style, build_settings_names);

  // the families exist from now on, so thermo and variables can refer to PD_FAMILY
  // (before a box exists, init_style creates it)
  if (!existing && families_were_built && comm->me == 0)
    utils::logmesg(lmp,
                   "{}: fix {} was removed: new bond families will be built from the "
                   "positions at the next run\n",
                   style, FixPDFamily::family_id());
  if (!existing) families_were_built = false;
  if (domain->box_exist && !pdfrac::compat::fix_by_id(modify, FixPDFamily::family_id()))
    modify->add_fix(fmt::format("{} all PD_FAMILY", FixPDFamily::family_id()));
}

/* ----------------------------------------------------------------------
   restart files: the damage law by name, and its values
------------------------------------------------------------------------- */

static constexpr int kLawNameSize = 32;

void PairPD::write_damage_law(FILE *fp)
{
  char name[kLawNameSize] = {0};
  std::strncpy(name, damage_law->name, kLawNameSize - 1);
  fwrite(name, sizeof(char), kLawNameSize, fp);
  fwrite(damage_values, sizeof(double), pdfrac::kMaxDamageParams, fp);
}

void PairPD::read_damage_law(FILE *fp)
{
  char name[kLawNameSize] = {0};
  if (comm->me == 0) {
    utils::sfread(FLERR, name, sizeof(char), kLawNameSize, fp, nullptr, error);
    utils::sfread(FLERR, damage_values, sizeof(double), pdfrac::kMaxDamageParams, fp, nullptr,
                  error);
  }
  MPI_Bcast(name, kLawNameSize, MPI_CHAR, 0, world);
  MPI_Bcast(damage_values, pdfrac::kMaxDamageParams, MPI_DOUBLE, 0, world);
  name[kLawNameSize - 1] = '\0';
  damage_law = pdfrac::find_damage_law(name);
  if (!damage_law) {
    std::string names;
    for (const auto &n : pdfrac::damage_law_names()) names += (names.empty() ? "" : ", ") + n;
    error->all(FLERR, "Pair style {}: restart file names damage law '{}', expected one of: {}",
               style, name, names);
  }
}

// graded node sets: horizons <rule>, patch yes|no
void PairPD::parse_graded_setting(const std::string &key, const std::string &val)
{
  if (key == "horizons") {
    if (!pdfrac::parse_horizon_rule(val, horizon_rule))
      error->all(FLERR,
                 "Pair style {}: unknown rule 'horizons {}' for bonds between nodes of different "
                 "horizons, expected min, max, mean or dual",
                 style, val);
  } else if (val == "yes" || val == "no") {
    patch_graded = val == "yes";
  } else
    error->all(FLERR, "Pair style {}: unknown value 'patch {}', expected yes or no", style, val);
}

// the rule for bonds across horizons and the patch-test correction (a block of restart
// files that has it)
void PairPD::write_graded_restart(FILE *fp)
{
  const int v[3] = {static_cast<int>(horizon_rule), patch_graded ? 1 : 0, built_graded ? 1 : 0};
  fwrite(v, sizeof(int), 3, fp);
}

void PairPD::read_graded_restart(FILE *fp)
{
  int v[3] = {0, 0, 0};
  if (comm->me == 0) utils::sfread(FLERR, v, sizeof(int), 3, fp, nullptr, error);
  MPI_Bcast(v, 3, MPI_INT, 0, world);
  const auto names = pdfrac::horizon_rule_names();
  if (v[0] < 0 || v[0] >= (int) names.size())
    error->all(FLERR, "Pair style {}: restart file names horizon rule {} of {} known", style, v[0],
               names.size());
  horizon_rule = static_cast<pdfrac::HorizonRule>(v[0]);
  patch_graded = v[1] != 0;
  built_graded = v[2] != 0;
}
