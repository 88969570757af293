/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond
   Bond-based peridynamics (Silling 2000; Silling & Askari 2005) with the Bobaru-group
   discretisation (Hu 2012; Hu, Ha & Bobaru 2010): one loop over bonds stored once.
------------------------------------------------------------------------- */

#include "pair_pd_bond.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "core/bond_kernel.h"
#include "core/cell_overlap.h"
#include "core/damage_law.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "fix_pd_fiber.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pd_bond_force.h"
#include "pdfrac_compat.h"
#include "pdfrac_contact.h"
#include "pdfrac_parse.h"
#include "math_const.h"
#include "update.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <string>
#include <type_traits>

using namespace LAMMPS_NS;
using MathConst::MY_PI;
using pdfrac::CriticalStretch;
using pdfrac::DamageRaisedCriticalStretch;
using pdfrac::PmbCriticalStretch;
using pdfrac::PmbFrozenCriticalStretch;
using pdfrac::PmbUniformCriticalStretch;

static const char cite_pdfrac[] =
    "pair pd/bond (PDFRAC): doi:10.1016/j.compstruc.2004.11.026, doi:10.1007/s10704-010-9442-4\n\n"
    "@Article{SillingAskari2005,\n"
    " author = {S. A. Silling and E. Askari},\n"
    " title = {A meshfree method based on the peridynamic model of solid mechanics},\n"
    " journal = {Computers \\& Structures}, year = 2005, volume = 83, pages = {1526--1535}\n}\n\n"
    "@PhdThesis{Hu2012,\n"
    " author = {W. Hu},\n"
    " title = {Peridynamic models for dynamic brittle fracture},\n"
    " school = {University of Nebraska-Lincoln}, year = 2012\n}\n\n"
    "@Article{HaBobaru2010,\n"
    " author = {Y. D. Ha and F. Bobaru},\n"
    " title = {Studies of dynamic crack propagation and crack branching with peridynamics},\n"
    " journal = {International Journal of Fracture}, year = 2010, volume = 162, pages = "
    "{229--244}\n}\n\n";

static constexpr const char *kFamilyId = FixPDFamily::family_id();
static constexpr const char *kLedgerId = "PD_LEDGER";
// the keywords of pair_style pd/bond, in the order the unknown-keyword error lists them
static const char *const kKeywords[] = {"model",   "thickness", "volume",  "kernel",   "contact",
                                        "surface", "damage",    "storage", "unstable", "compat"};

// a raw critical stretch above this is warned about
static constexpr double kLargeCriticalStretch = 0.1;

// a contact candidate node's slack covers this many steps at its last speed
static constexpr double kContactLookahead = 16.0;

/* ---------------------------------------------------------------------- */

PairPDBond::PairPDBond(LAMMPS *lmp) :
    Pair(lmp), model(pdfrac::Model::ThreeD), kernel(pdfrac::find_kernel("constant")),
    volume_rule(pdfrac::VolumeRule::HHB), thickness(1.0), compat_pmb(false), model_set(false),
    volume_set(false), thickness_set(false), contact_set(false), contact(CONTACT_NONE),
    contact_cut(0.0), dt_stable(0.0), surface(false), storage(STORAGE_AUTO),
    damage_law(&pdfrac::damage_law<CriticalStretch>()), damage_values(), step_law(damage_law),
    unstable_warn(false), energy_broken(0.0), track_broken(false), broke_now(false),
    reverse_broken(false), families_were_built(false), c0(nullptr), s00(nullptr), alpha(nullptr),
    delta(nullptr), youngs(nullptr), g0(nullptr), cfiber(nullptr), s0fiber(nullptr),
    any_lamina(false), lamina_logged(false), cut_global(0.0), max_spacing(0.0), family(nullptr),
    s0_new(nullptr), stiffness(nullptr), node_damage(nullptr), intact_now(nullptr), nmax(0),
    nmax_stiffness(0), nmax_damage(0), coef_version(-1), pmb_tracking(false), all_alpha_zero(false),
    s0_track_next(true), uniform_s00(false), s0_from_bonds(false), threshold_is_s00(false),
    uniform_pmb_alpha(false), pmb_per_bond(false), pmb_s00_min(0.0), pmb_alpha_max(0.0),
    track_min_stretch(false), uniform_volume(false), uniform_v(1.0), kernel_logged(false),
    contact_found_now(false), contact_box_fixed(false), contact_counted_ghosts_count(0.0)
{
  if (lmp->citeme) lmp->citeme->add(cite_pdfrac);
  single_enable = 0;
  restartinfo = 1;
  manybody_flag = 1;    // bond forces are not pairwise over a neighbour list
  no_virial_fdotr_compute = 1;
  comm_reverse = 3;    // 1: compat pmb's s0; 3: the ledger's broken-bond forces
  model = domain->dimension == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
}

PairPDBond::~PairPDBond()
{
  if (copymode) return;
  if (PDFRAC_COMPAT::fix_by_id(modify, kFamilyId)) modify->delete_fix(kFamilyId);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(c0);
    memory->destroy(s00);
    memory->destroy(alpha);
    memory->destroy(delta);
    memory->destroy(youngs);
    memory->destroy(g0);
    memory->destroy(cfiber);
    memory->destroy(s0fiber);
  }
  memory->destroy(s0_new);
  memory->destroy(stiffness);
  memory->destroy(node_damage);
  memory->destroy(intact_now);
}

/* ---------------------------------------------------------------------- */

void PairPDBond::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  // the diagonal pairs count as set for LAMMPS's Pair::init, so that init_style can name a
  // missing one (delta = 0 marks it)
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = i == j ? 1 : 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(c0, n + 1, n + 1, "pair:c0");
  memory->create(s00, n + 1, n + 1, "pair:s00");
  memory->create(alpha, n + 1, n + 1, "pair:alpha");
  memory->create(delta, n + 1, n + 1, "pair:delta");
  memory->create(youngs, n + 1, n + 1, "pair:youngs");
  memory->create(g0, n + 1, n + 1, "pair:g0");
  memory->create(cfiber, n + 1, n + 1, "pair:cfiber");
  memory->create(s0fiber, n + 1, n + 1, "pair:s0fiber");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) cfiber[i][j] = s0fiber[i][j] = delta[i][j] = 0.0;
  lamina.assign(n + 1, Lamina{false, false, 0, 0, 0, 0, 0, 0.5, nullptr, pdfrac::LaminaConstants{}});
  pair_kernel.assign((n + 1) * (n + 1), nullptr);
  any_lamina = false;
}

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
    thickness = PDFRAC_NS::finite_numeric(FLERR, arg[iarg + 1], lmp, cmd, "thickness");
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
                   PDFRAC_NS::contact_law_list(true));
      const int used = PDFRAC_NS::parse_contact_law(FLERR, lmp, cmd, key, iarg + 1, narg, arg, true,
                                                    contact_law);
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
    values[k] = PDFRAC_NS::finite_numeric(FLERR, given[k], lmp, cmd, name);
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
                   kFamilyId);
  if (!existing) families_were_built = false;
  if (domain->box_exist && !PDFRAC_COMPAT::fix_by_id(modify, kFamilyId))
    modify->add_fix(fmt::format("{} all PD_FAMILY", kFamilyId));
}

/* ----------------------------------------------------------------------
   pair_coeff I J E G0 delta
   pair_coeff I J raw c delta s0 [alpha]   (peri/pmb's numbers; alpha needs compat pmb)
------------------------------------------------------------------------- */

void PairPDBond::coeff(int narg, char **arg)
{
  if (narg < 5)
    error->all(FLERR,
               "Pair coeff pd/bond: expected 'I J E G0 delta' or 'I J raw c delta s0 [alpha]', "
               "got {} arguments",
               narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  if (strcmp(arg[2], "lamina") == 0) {
    coeff_lamina(narg, arg, ilo, ihi, jlo, jhi);
    return;
  }

  double c_one, s0_one, delta_one, alpha_one = 0.0, youngs_one = 0.0, g0_one = 0.0;
  if (strcmp(arg[2], "raw") == 0) {
    if (narg != 6 && narg != 7)
      error->all(FLERR,
                 "Pair coeff pd/bond raw: expected 'I J raw c delta s0 [alpha]', got {} "
                 "arguments",
                 narg);
    const std::string cmd = "Pair coeff pd/bond raw";
    c_one = PDFRAC_NS::finite_numeric(FLERR, arg[3], lmp, cmd, "c");
    delta_one = PDFRAC_NS::finite_numeric(FLERR, arg[4], lmp, cmd, "horizon delta");
    s0_one = PDFRAC_NS::finite_numeric(FLERR, arg[5], lmp, cmd, "s0");
    if (narg == 7) alpha_one = PDFRAC_NS::finite_numeric(FLERR, arg[6], lmp, cmd, "alpha");
    if (!(c_one > 0.0)) error->all(FLERR, "Pair coeff pd/bond raw: c must be > 0, got {}", arg[3]);
    if (!(s0_one > 0.0))
      error->all(FLERR, "Pair coeff pd/bond raw: s0 must be > 0, got {}", arg[5]);
    if (alpha_one != 0.0 && !compat_pmb)
      error->all(FLERR, "Pair coeff pd/bond raw: alpha = {} needs pair_style pd/bond compat pmb",
                 arg[6]);
    // linear bonds far beyond the strains of brittle solids (1e-4 to 1e-2)
    if (s0_one > kLargeCriticalStretch && comm->me == 0)
      error->warning(FLERR,
                     "Pair coeff pd/bond raw: critical stretch s0 = {} is above {}: a bond "
                     "would stay linear up to {:.3g} times its length (brittle solids have s0 "
                     "of 1e-4 to 1e-2; is s0 in the right position, 'I J raw c delta s0'?)",
                     arg[5], kLargeCriticalStretch, 1.0 + s0_one);
  } else {
    if (narg != 5)
      error->all(FLERR, "Pair coeff pd/bond: expected 'I J E G0 delta', got {} arguments", narg);
    const std::string cmd = "Pair coeff pd/bond";
    const double youngs_in =
        PDFRAC_NS::finite_numeric(FLERR, arg[2], lmp, cmd, "Young's modulus E");
    const double g0_in = PDFRAC_NS::finite_numeric(FLERR, arg[3], lmp, cmd, "fracture energy G0");
    delta_one = PDFRAC_NS::finite_numeric(FLERR, arg[4], lmp, cmd, "horizon delta");
    // E in pressure units: c0 in force/volume^2 needs it in energy/volume
    const double youngs = youngs_in / force->nktv2p;
    if (!(youngs_in > 0.0))
      error->all(FLERR, "Pair coeff pd/bond: Young's modulus E must be > 0, got {}", arg[2]);
    if (!(g0_in > 0.0))
      error->all(FLERR, "Pair coeff pd/bond: fracture energy G0 must be > 0, got {}", arg[3]);
    if (!(delta_one > 0.0))
      error->all(FLERR, "Pair coeff pd/bond: horizon delta must be > 0, got {}", arg[4]);
    youngs_one = youngs;
    g0_one = g0_in;
    const auto bc = pdfrac::bond_constants(model, *kernel, youngs, g0_in, delta_one, thickness);
    c_one = bc.c0;
    s0_one = bc.s0;
    if (comm->me == 0)
      utils::logmesg(lmp,
                     "pd/bond: types {} {}: {} {} kernel, c0 = {:.8g}, s0 = {:.8g} "
                     "(forced Poisson ratio {:.4g})\n",
                     arg[0], arg[1], pdfrac::model_name(model), kernel->name, c_one, s0_one,
                     pdfrac::forced_poisson_ratio(model));
  }
  if (!(delta_one > 0.0))
    error->all(FLERR, "Pair coeff pd/bond: horizon delta must be > 0, got {}", delta_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      c0[i][j] = c_one;
      s00[i][j] = s0_one;
      alpha[i][j] = alpha_one;
      delta[i][j] = delta_one;
      youngs[i][j] = youngs_one;
      g0[i][j] = g0_one;
      setflag[i][j] = 1;
      // an isotropic pair_coeff replaces a lamina of the type
      if (i == j && lamina[i].on) {
        lamina[i].on = false;
        pair_kernel[i * (atom->ntypes + 1) + i] = nullptr;
      }
      count++;
    }
  if (count == 0) error->all(FLERR, "Pair coeff pd/bond: no type pair in {} {}", arg[0], arg[1]);
}

/* ----------------------------------------------------------------------
   the default model follows the dimension, which may be set after pair_style
------------------------------------------------------------------------- */

void PairPDBond::check_model_fits_dimension()
{
  const int dim = domain->dimension;
  if (!model_set) model = dim == 2 ? pdfrac::Model::PlaneStress : pdfrac::Model::ThreeD;
  if (pdfrac::model_dimension(model) != dim)
    error->all(FLERR, "Pair style pd/bond: model {} does not fit a {}D simulation (dimension {})",
               pdfrac::model_name(model), dim, dim);
  if (thickness_set && dim == 3)
    error->all(FLERR, "Pair style pd/bond: thickness is for 2D models only");
}

/* ---------------------------------------------------------------------- */

double PairPDBond::node_spacing(double volume) const
{
  if (domain->dimension == 2) return sqrt(volume / thickness);
  return cbrt(volume);
}

void PairPDBond::init_style()
{
  if (!atom->peri_flag) error->all(FLERR, "Pair style pd/bond requires atom_style peri");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Pair style pd/bond requires an atom map, see atom_modify map");
  if (force->pair != this)
    error->all(FLERR, "Pair style pd/bond cannot be a sub-style of pair_style hybrid or "
                      "hybrid/overlay");
  if (!force->newton_pair)
    error->all(FLERR, "Pair style pd/bond requires newton pair on (bonds are stored once)");
  if (offset_flag)
    error->all(FLERR, "Pair style pd/bond: pair_modify shift yes has no meaning for bonds (their "
                      "energy is zero at the reference length); use pair_modify shift no");
  // (the diagonal setflag is always 1, see allocate)
  for (int i = 1; i <= atom->ntypes; i++)
    if (!(delta[i][i] > 0.0))
      error->all(FLERR,
                 "Pair coeff pd/bond: no pair_coeff for types {} {}: every atom type needs "
                 "'pair_coeff {} {} ...' (pairs of two types are mixed from them)",
                 i, i, i, i);
  check_model_fits_dimension();
  // a later isotropic pair_coeff may have replaced every lamina
  any_lamina = false;
  for (size_t i = 1; i < lamina.size(); i++) any_lamina = any_lamina || lamina[i].on;
  if (any_lamina && model != pdfrac::Model::PlaneStress)
    error->all(FLERR,
               "Pair style pd/bond: lamina types are 2D plane-stress laminae (model "
               "plane/stress), not {}",
               pdfrac::model_name(model));
  if (any_lamina && compat_pmb)
    error->all(FLERR, "Pair style pd/bond: lamina types cannot be used with compat pmb");

  // node spacing for partial volumes comes from node volumes, no lattice needed
  double vmax = 0.0;
  tagint bad = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->vfrac[i] > 0.0) && (bad == 0 || atom->tag[i] < bad)) bad = atom->tag[i];
    vmax = MAX(vmax, atom->vfrac[i]);
  }
  double vmax_all = 0.0;
  MPI_Allreduce(&vmax, &vmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  tagint bad_all = 0;
  tagint bad_key = bad ? bad : MAXTAGINT;
  MPI_Allreduce(&bad_key, &bad_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (bad_all != MAXTAGINT)
    error->all(FLERR,
               "Pair style pd/bond: node volumes must be > 0, atom {} has none (set group "
               "... volume)",
               bad_all);
  max_spacing = node_spacing(vmax_all);

  // contact finds its candidates itself (core/contact_search.h): no LAMMPS neighbour list,
  // whose cutoff would be the contact distance plus the whole skin
  contact_cut = contact != CONTACT_NONE ? 1.35 * max_spacing : 0.0;

  Fix *holder = PDFRAC_COMPAT::fix_by_id(modify, kFamilyId);
  if (holder && !dynamic_cast<FixPDFamily *>(holder))
    error->all(FLERR,
               "Pair style pd/bond: fix {} (style {}) is not the internal fix of the bond "
               "families; the ID {} is reserved for pd/bond, give your fix another ID",
               kFamilyId, holder->style, kFamilyId);
  // the broken bonds went with the fix: new families would heal the damage
  if (!holder && families_were_built)
    error->all(FLERR,
               "Pair style pd/bond: fix {} was removed (unfix) after its bond families were "
               "built, with their broken bonds; give the pair_style command again to build new "
               "families from the current positions, or read a restart",
               kFamilyId);
  if (!holder) modify->add_fix(fmt::format("{} all PD_FAMILY", kFamilyId));
  family = FixPDFamily::find(modify);
  if (!family) error->all(FLERR, "Pair style pd/bond: internal fix {} is missing", kFamilyId);
  // a fix command with its ID replaces the fix (LAMMPS deletes the old one first)
  if (families_were_built && !family->built())
    error->all(FLERR,
               "Pair style pd/bond: fix {} was replaced by a new fix command after its bond "
               "families were built, with their broken bonds; the ID {} is reserved for "
               "pd/bond (give the pair_style command again to build new families)",
               kFamilyId, kFamilyId);
  // the energy ledger: idle unless a compute pd/energy/ledger asks or the time step exceeds
  // the stable bound (then it stops a run that goes unstable)
  if (!PDFRAC_COMPAT::fix_by_id(modify, kLedgerId))
    modify->add_fix(fmt::format("{} all PD_LEDGER", kLedgerId));
}

double PairPDBond::init_one(int i, int j)
{
  if (setflag[i][j] == 0) mix(i, j);
  c0[j][i] = c0[i][j];
  s00[j][i] = s00[i][j];
  alpha[j][i] = alpha[i][j];
  delta[j][i] = delta[i][j];
  // fiber bonds join nodes of one lamina type; c0_f = c0_f A / A, A = node spacing x h
  cfiber[i][j] = cfiber[j][i] = 0.0;
  s0fiber[i][j] = s0fiber[j][i] = 0.0;
  if (i == j && lamina[i].on && max_spacing > 0.0) {
    cfiber[i][i] = lamina[i].constants.c_fiber_line / (max_spacing * thickness);
    s0fiber[i][i] = lamina[i].constants.s0_fiber;
  }
  // the ghosts must also hold every contact partner (contact distance + skin)
  const double cut = MAX(pdfrac::family_cutoff(volume_rule, delta[i][j], max_spacing), contact_cut);
  if (i == 1 && j == 1) cut_global = 0.0;
  cut_global = MAX(cut_global, cut);
  return cut;
}

const pdfrac::Kernel &PairPDBond::kernel_of(int itype, int jtype) const
{
  const pdfrac::Kernel *k =
      pair_kernel.empty() ? nullptr : pair_kernel[(size_t) itype * (atom->ntypes + 1) + jtype];
  return k ? *k : *kernel;
}

// partial volume x kernel shape of a pair inside the family cutoff
double PairPDBond::pair_weight(const pdfrac::Kernel &k, const double *xi, double r0, double horizon,
                               double dx) const
{
  const double fraction = volume_rule == pdfrac::VolumeRule::PAAC
                              ? pdfrac::paac_fraction(xi[0], xi[1], dx, horizon)
                              : pdfrac::volume_fraction(volume_rule, r0, horizon, dx);
  return fraction * k.shape(r0 / horizon);
}

bool PairPDBond::make_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                           double &weight) const
{
  const double horizon = delta[itype][jtype];
  const double dx = 0.5 * (node_spacing(vi) + node_spacing(vj));
  if (!pdfrac::in_family(volume_rule, r0, horizon, dx)) return false;
  weight = pair_weight(kernel_of(itype, jtype), xi, r0, horizon, dx);
  // a weight at round-off level (a conical bond at r0 = delta) is no bond: the family
  // must not depend on the last bit of the coordinates
  return weight > 1.0e-12;
}

double PairPDBond::bond_stiffness(int itype, int jtype, int kind) const
{
  return kind == BOND_FIBER ? cfiber[itype][jtype] : c0[itype][jtype];
}

double PairPDBond::bulk_stiffness(int itype) const
{
  const double d = delta[itype][itype];
  const pdfrac::Kernel &k = kernel_of(itype, itype);
  if (domain->dimension == 2)
    return 2.0 * MY_PI * thickness * c0[itype][itype] * d * d * d * k.moment(2);
  return 4.0 * MY_PI * c0[itype][itype] * d * d * d * d * k.moment(3);
}

/* ----------------------------------------------------------------------
   bonds between types without their own pair_coeff: engineering inputs mix as springs in
   series (harmonic means of E and G0), raw ones by harmonic c and geometric s0; the
   horizon is the mean of the two
------------------------------------------------------------------------- */

void PairPDBond::mix(int i, int j)
{
  if (!setflag[i][i] || !setflag[j][j])
    error->all(FLERR,
               "Pair style pd/bond: pair_coeff {} {} is not set, and cannot be mixed without "
               "pair_coeff {} {} and {} {}",
               i, j, i, i, j, j);
  auto harmonic = [](double a, double b) { return 2.0 * a * b / (a + b); };
  delta[i][j] = 0.5 * (delta[i][i] + delta[j][j]);
  alpha[i][j] = 0.5 * (alpha[i][i] + alpha[j][j]);
  // two lamina types (plies) with one kernel keep it between them
  const size_t ni = atom->ntypes + 1;
  const pdfrac::Kernel *ki = pair_kernel[i * ni + i], *kj = pair_kernel[j * ni + j];
  pair_kernel[i * ni + j] = pair_kernel[j * ni + i] = (ki == kj) ? ki : nullptr;
  if (youngs[i][i] > 0.0 && youngs[j][j] > 0.0) {
    youngs[i][j] = harmonic(youngs[i][i], youngs[j][j]);
    g0[i][j] = harmonic(g0[i][i], g0[j][j]);
    const auto bc = pdfrac::bond_constants(model, kernel_of(i, j), youngs[i][j], g0[i][j],
                                           delta[i][j], thickness);
    c0[i][j] = bc.c0;
    s00[i][j] = bc.s0;
  } else {
    youngs[i][j] = g0[i][j] = 0.0;
    c0[i][j] = harmonic(c0[i][i], c0[j][j]);
    s00[i][j] = sqrt(s00[i][i] * s00[j][j]);
  }
  if (comm->me == 0)
    utils::logmesg(lmp, "pd/bond: types {} {} mixed: c0 = {:.8g}, s0 = {:.8g}, delta = {:.8g}\n", i,
                   j, c0[i][j], s00[i][j], delta[i][j]);
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   one step: begin_step (bookkeeping), the bond loop and the contact loop over all local
   nodes into the LAMMPS arrays, end_step (communication of the bookkeeping)
------------------------------------------------------------------------- */

void PairPDBond::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  begin_step();
  LoopOutput out = serial_output();
  bond_loop(0, atom->nlocal, out);
  contact_loop(0, (int) contact_pairs.size(), out);
  eng_vdwl += out.eng;
  for (int k = 0; k < 6; k++) virial[k] += out.virial[k];
  end_step(out);
}

PairPDBond::LoopOutput PairPDBond::serial_output()
{
  LoopOutput out;
  out.f = atom->f;
  out.eatom = eatom;
  out.vatom = vatom;
  out.s0next = s0_new;
  out.intact = intact_now;
  out.partner = partner_rows(0);
  out.eng = 0.0;
  for (double &v : out.virial) v = 0.0;
  out.nbreak = 0;
  out.eng_broken = 0.0;
  out.broken_events = track_broken ? &broken_events : nullptr;
  out.nonfinite = 0;
  return out;
}

void PairPDBond::grow_partner_rows(int nslots)
{
  if ((int) partner_store.size() < nslots) partner_store.resize(nslots);
  const size_t need = 4 * (size_t) (atom->nlocal + atom->nghost) + 4;
  for (int k = 0; k < nslots; k++)
    if (partner_store[k].size() < need) partner_store[k].resize(need);
}

double *PairPDBond::partner_rows(int slot)
{
  // a row never straddles two cache lines
  const auto at = reinterpret_cast<std::uintptr_t>(partner_store[slot].data());
  return reinterpret_cast<double *>((at + 31) & ~(std::uintptr_t) 31);
}

void PairPDBond::begin_step(bool contact_scan)
{
  // a run without setup ('run N pre no') finds the partners as IDs
  family->ensure_local();
  if (coef_version != family->geometry_version()) update_bond_coefficients();
  const int nall = atom->nlocal + atom->nghost;
  pmb_tracking = compat_pmb && (!all_alpha_zero || s0_track_next || family->fresh);
  track_min_stretch = pmb_tracking && (uniform_pmb_alpha || pmb_per_bond);
  // (the per-bond rule takes s00 from the first step on: peri/pmb's smin starts at -DBL_MAX)
  threshold_is_s00 = uniform_s00 && all_alpha_zero && (s0_from_bonds || PDFRAC_PMB_PER_BOND_S0);
  // the law of this step, whose node state is kept below and in end_step
  if (!compat_pmb)
    step_law = plain_damage_law();
  else if (!pmb_tracking)
    step_law = &pdfrac::damage_law<PmbFrozenCriticalStretch>();
  else
    step_law = track_min_stretch ? &pdfrac::damage_law<PmbUniformCriticalStretch>()
                                 : &pdfrac::damage_law<PmbCriticalStretch>();
  if (step_law->tracks_node_s0) {
    if (atom->nmax > nmax) {
      memory->destroy(s0_new);
      nmax = atom->nmax;
      memory->create(s0_new, nmax, "pair:s0_new");
    }
    for (int i = 0; i < nall; i++) s0_new[i] = -DBL_MAX;
  } else if (step_law->uses_damage) {
    grow_damage_arrays();
    // node damage is stored by local index: after reneighbouring (sorting, migration)
    // it is rebuilt from the bond states before it is used
    if (neighbor->ago == 0) recount_node_damage();
    for (int i = 0; i < nall; i++) intact_now[i] = 0.0;
  }
  contact_found_now = contact != CONTACT_NONE && update_contact_pairs(contact_scan);
  // a fix that changes the box changes the minimum image of the reference positions, from
  // which peri/pmb takes the contact distance at every step
  if (contact != CONTACT_NONE && !contact_box_fixed)
    for (auto &p : contact_pairs) p.d = contact_distance(p.i, p.j);
  // (a threaded variant grows one set per thread before its parallel region)
  grow_partner_rows(1);
  if ((int) no_bonds_before.size() < atom->nlocal) no_bonds_before.resize(atom->nmax, 0);
}

void PairPDBond::end_step(const LoopOutput &total)
{
  energy_broken += total.eng_broken;
  // one collective per step: a node with a non-finite force, and whether a bond broke
  bigint mine[2] = {(bigint) total.nonfinite, total.nbreak > 0 ? 1 : 0}, any[2] = {0, 0};
  MPI_Allreduce(mine, any, 2, MPI_LMP_BIGINT, MPI_MAX, world);
  const bigint bad_any = any[0];
  if (track_broken) gather_broken_forces(any[1] > 0);
  // an unstable run ends here with a reason, not as a silent NaN run
  if (bad_any)
    error->all(FLERR,
               "Pair style pd/bond: non-finite force on atom {} at step {}: the run is "
               "unstable (timestep {:.6g}, stable bound {:.6g})",
               bad_any, update->ntimestep, update->dt, dt_stable);

  if (step_law->tracks_node_s0) {
    // each node's critical stretch for the next step: max over both ends of its bonds
    PDFRAC_COMPAT::reverse_comm(comm, this);
    double *s0 = atom->s0;
    // the compute right after the families were built is peri/pmb's setup, when its
    // bonds do not exist yet: s0 stays unset (DBL_MAX), nothing breaks at step 1
    if (!family->fresh && pmb_per_bond) {
      // s0_new holds the largest -s of each node's intact bonds
      double *smin = PDFRAC_COMPAT::pmb_node_min_stretch(atom);
      for (int i = 0; i < atom->nlocal; i++)
        smin[i] = s0_new[i] == -DBL_MAX ? -DBL_MAX : -s0_new[i];
      s0_from_bonds = true;
    } else if (!family->fresh && track_min_stretch) {
      const double s00_all = s00[1][1], alpha_all = alpha[1][1];
      for (int i = 0; i < atom->nlocal; i++)
        s0[i] = (s0_new[i] == -DBL_MAX)
                    ? DBL_MAX
                    : PmbUniformCriticalStretch::node_s0(s00_all, alpha_all, s0_new[i]);
      s0_from_bonds = true;
    } else if (!family->fresh) {
      for (int i = 0; i < atom->nlocal; i++) s0[i] = (s0_new[i] == -DBL_MAX) ? DBL_MAX : s0_new[i];
      s0_from_bonds = true;
    }
  } else if (step_law->uses_damage)
    update_node_damage();
  if (compat_pmb && all_alpha_zero) {
    // s0 changes only after a bond broke (or when the bonds appear, after the fresh step)
    s0_track_next = any[1] > 0 || family->fresh;
  }
  family->fresh = false;
}

/* ----------------------------------------------------------------------
   the loop's view of each table entry: 1/r0, c w, the pair's s0 and alpha
------------------------------------------------------------------------- */

void PairPDBond::update_bond_coefficients()
{
  // entry 2k: geometry k of the family's table; 2k + 1: the same for a no-fail bond
  coefs.clear();
  // a fiber bond is one more entry, with the fiber micromodulus and critical stretch
  for (const auto &g : family->geometry_table()) {
    const bool fiber = g.kind == BOND_FIBER;
    const double cw = (fiber ? cfiber : c0)[g.itype][g.jtype] * g.weight;
    const BondCoef e{1.0 / g.r0,
                     cw,
                     cw * uniform_v,
                     (fiber ? s0fiber : s00)[g.itype][g.jtype],
                     fiber ? 0.0 : alpha[g.itype][g.jtype],
                     g.r0,
                     g.weight,
                     false,
                     (unsigned char) g.kind};
    coefs.push_back(e);
    coefs.push_back(e);
    coefs.back().nofail = true;
  }
  coef_version = family->geometry_version();
}

/* ----------------------------------------------------------------------
   short-range contact: nodes closer than d = min(0.9 |xi0|, 1.35 lc) (peri/pmb's contact
   distance) repel with the force F(d - r) of the contact law (core/contact_law.h); the
   default, peri/pmb's, is 15 c V_i V_j (d - r) / delta (EMU theory manual, Silling 2005).
   The force on j is the opposite of the force on i. Candidates are the pairs closer than
   d + s_i + s_j at their nodes' reference positions (where each node was when its slack
   s was set): no other pair comes closer than d before one of its nodes moved more than
   its slack. All are found after reneighbouring (new local indices); in between, only the
   pairs of the nodes that moved out of their slack are found again.
------------------------------------------------------------------------- */

// scan = false: only the full search after reneighbouring; the caller counts the nodes out
// of their slack itself (count_contact_moved) and calls refresh_contact_pairs if there are
// any. Returns whether the full search ran.
bool PairPDBond::update_contact_pairs(bool scan)
{
  const int nall = atom->nlocal + atom->nghost;
  if (neighbor->ago == 0 || (int) contact_slack_of.size() != nall) {
    find_contact_pairs();
    return true;
  }
  if (scan && count_contact_moved(0, atom->nlocal) + count_contact_moved_ghosts() > 0)
    refresh_contact_pairs();
  return false;
}

// the local nodes [kfrom, kto) out of their slack
int PairPDBond::count_contact_moved(int kfrom, int kto) const
{
  if (kto <= kfrom) return 0;
  return pdfrac::count_beyond_slack(kto - kfrom, atom->x[kfrom], &contact_xref[3 * kfrom],
                                    &contact_slack_of[kfrom]);
}

// the ghosts out of their slack, but for the images of local nodes: each moved as its node
// did, to round-off (a contact force, 0 at the contact distance, is continuous there)
int PairPDBond::count_contact_moved_ghosts() const
{
  if (!contact_box_fixed) return count_contact_moved(atom->nlocal, atom->nlocal + atom->nghost);
  return pdfrac::count_beyond_slack_listed((int) contact_counted_ghosts.size(),
                                           contact_counted_ghosts.data(), atom->x[0],
                                           contact_xref.data(), contact_slack_of.data());
}

void PairPDBond::refresh_contact_pairs()
{
  const int nall = atom->nlocal + atom->nghost;
  const double *x = atom->x[0];
  double *xref = contact_xref.data();
  contact_moved.clear();
  contact_is_moved.assign(nall, 0);
  for (int k = 0; k < nall; k++) {
    const double dx = x[3 * k] - xref[3 * k], dy = x[3 * k + 1] - xref[3 * k + 1],
                 dz = x[3 * k + 2] - xref[3 * k + 2];
    if (dx * dx + dy * dy + dz * dz > contact_slack_of[k] * contact_slack_of[k]) {
      contact_moved.push_back(k);
      contact_is_moved[k] = 1;
    }
  }
  if (contact_moved.empty()) return;
  // a node and its periodic images on this rank move together, whichever of them was found
  // (round-off can put one just inside its slack): the images are not counted every step
  if (contact_box_fixed) {
    const tagint *tag = atom->tag;
    const size_t found = contact_moved.size();
    for (size_t q = 0; q < found; q++)
      for (int j = atom->map(tag[contact_moved[q]]); j >= 0; j = atom->sametag[j])
        if (j < nall && !contact_is_moved[j]) {
          contact_moved.push_back(j);
          contact_is_moved[j] = 1;
        }
    // in index order, as found without the images
    if (contact_moved.size() > found) std::sort(contact_moved.begin(), contact_moved.end());
  }

  // a moved node's new slack from its speed since its last reference: a fast fragment gets
  // a wide margin and is not searched around again every few steps
  const double smin = contact_slack(), smax = contact_slack_max();
  for (int k : contact_moved) {
    const double dx = x[3 * k] - xref[3 * k], dy = x[3 * k + 1] - xref[3 * k + 1],
                 dz = x[3 * k + 2] - xref[3 * k + 2];
    const double steps = (double) MAX(update->ntimestep - contact_ref_step[k], (bigint) 1);
    const double ahead = kContactLookahead * sqrt(dx * dx + dy * dy + dz * dz) / steps;
    contact_slack_of[k] = MIN(MAX(ahead, smin), smax);
    for (int d = 0; d < 3; d++) xref[3 * k + d] = x[3 * k + d];
    contact_ref_step[k] = update->ntimestep;
  }
  size_t kept = 0;
  for (const auto &p : contact_pairs)
    if (!contact_is_moved[p.i] && !contact_is_moved[p.j]) contact_pairs[kept++] = p;
  contact_pairs.resize(kept);
  contact_candidates.clear();
  contact_search.refresh(contact_moved, atom->nlocal, xref, contact_slack_of.data(), atom->tag,
                         contact_cut, contact_candidates);
  add_contact_pairs();
}

void PairPDBond::find_contact_pairs()
{
  const int nall = atom->nlocal + atom->nghost;
  contact_xref.assign(atom->x[0], atom->x[0] + 3 * nall);
  contact_slack_of.assign(nall, contact_slack());
  contact_ref_step.assign(nall, update->ntimestep);
  // the ghosts that are no image of a local node; when a fix changes the box, an image
  // moves differently from its node and is counted too
  const int nlocal = atom->nlocal;
  contact_box_fixed = !PDFRAC_COMPAT::fix_changes_box(modify);
  contact_counted_ghosts.clear();
  if (contact_box_fixed)
    for (int k = nlocal; k < nall; k++) {
      const int owner = atom->map(atom->tag[k]);
      if (owner < 0 || owner >= nlocal) contact_counted_ghosts.push_back(k);
    }
  contact_pairs.clear();
  contact_candidates.clear();
  contact_search.find(atom->nlocal, nall, contact_xref.data(), contact_slack_of.data(), atom->tag,
                      contact_cut, contact_candidates);
  add_contact_pairs();
}

// the candidates within the largest contact distance plus the slacks (each pair once over
// all ranks, oriented by atom ID: which node's volume enters the force does not depend on
// the ranks) that are within their own contact distance plus the slacks
void PairPDBond::add_contact_pairs()
{
  const double *xref = contact_xref.data();
  const double *slack = contact_slack_of.data();
  for (const auto &c : contact_candidates) {
    const int i = c.a, j = c.b;
    const double dx = xref[3 * i] - xref[3 * j], dy = xref[3 * i + 1] - xref[3 * j + 1],
                 dz = xref[3 * i + 2] - xref[3 * j + 2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double d = contact_distance(i, j);
    // in a box that a fix changes, d follows the box (below): up to the largest contact distance
    const double dmax = (contact_box_fixed ? d : contact_cut) + slack[i] + slack[j];
    if (rsq < dmax * dmax) contact_pairs.push_back({i, j, d});
  }
}

// peri/pmb's contact distance: 0.9 of the nodes' reference distance (the minimum image in the
// current box), at most the largest one
double PairPDBond::contact_distance(int i, int j) const
{
  double **x0 = atom->x0;
  double dx0 = x0[i][0] - x0[j][0], dy0 = x0[i][1] - x0[j][1], dz0 = x0[i][2] - x0[j][2];
  if (domain->xperiodic || domain->yperiodic || domain->zperiodic)
    PDFRAC_COMPAT::minimum_image(domain, dx0, dy0, dz0);
  return MIN(0.9 * sqrt(dx0 * dx0 + dy0 * dy0 + dz0 * dz0), contact_cut);
}

// the smallest slack is below the gap between the nearest nodes of a grid and their
// contact distance (0.9 spacing), so that the nodes of an intact body are no candidates;
// a slack above half the skin is never used up (reneighbouring comes first)
double PairPDBond::contact_slack() const
{
  return MIN(0.04 * max_spacing, 0.5 * neighbor->skin);
}

double PairPDBond::contact_slack_max() const
{
  return 0.5 * neighbor->skin;
}

namespace {
// how contact_eval calls the law: the pmb law inlined (the default, in peri/pmb's round-off),
// any other through its handle
struct PmbContactCall {
  bool is_pmb() const { return true; }
  bool uses_radius() const { return false; }
  double force_density(const pdfrac::ContactBodies &b, double overlap) const
  {
    return pdfrac::PmbContact::force_density(nullptr, b, overlap);
  }
  double energy_density(const pdfrac::ContactBodies &b, double overlap, double fd) const
  {
    return pdfrac::PmbContact::energy_density(nullptr, b, overlap, fd);
  }
};
struct ContactLawCall {
  const pdfrac::ContactChoice &choice;
  bool is_pmb() const { return false; }
  bool uses_radius() const { return choice.law->uses_radius; }
  double force_density(const pdfrac::ContactBodies &b, double overlap) const
  {
    return choice.law->force_density(choice.coeff, b, overlap);
  }
  double energy_density(const pdfrac::ContactBodies &b, double overlap, double fd) const
  {
    return choice.law->energy_density(choice.coeff, b, overlap, fd);
  }
};
}    // namespace

void PairPDBond::contact_loop(int kfrom, int kto, LoopOutput &out)
{
  if (contact == CONTACT_NONE) return;
  if (strcmp(contact_law.law->name, pdfrac::PmbContact::name()) == 0) {
    if (evflag)
      contact_eval<PmbContactCall, 1>(kfrom, kto, out, PmbContactCall());
    else
      contact_eval<PmbContactCall, 0>(kfrom, kto, out, PmbContactCall());
  } else {
    if (evflag)
      contact_eval<ContactLawCall, 1>(kfrom, kto, out, ContactLawCall{contact_law});
    else
      contact_eval<ContactLawCall, 0>(kfrom, kto, out, ContactLawCall{contact_law});
  }
}

template <class Law, int EVFLAG>
void PairPDBond::contact_eval(int kfrom, int kto, LoopOutput &out, const Law &law)
{
  double *const *const x = atom->x;
  double *const *const f = out.f;
  const double *const vfrac = atom->vfrac;
  const int *const type = atom->type;
  const ContactPair *pairs = contact_pairs.data();
  // compat pmb: peri/pmb gives node j the force density of node i (from V_j)
  const bool same_density = compat_pmb && law.is_pmb();

  for (int k = kfrom; k < kto; k++) {
    const int i = pairs[k].i, j = pairs[k].j;
    const double d = pairs[k].d;
    const double delx = x[i][0] - x[j][0];
    const double dely = x[i][1] - x[j][1];
    const double delz = x[i][2] - x[j][2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    if (rsq >= d * d) continue;
    const double r = sqrt(rsq);
    const double overlap = d - r;
    const int itype = type[i], jtype = type[j];
    pdfrac::ContactBodies bi{vfrac[i], vfrac[j], c0[itype][jtype], delta[itype][jtype], 0.0};
    if (law.uses_radius()) bi.r_eff = contact_radius(vfrac[i], vfrac[j]);
    const pdfrac::ContactBodies bj{bi.vj, bi.vi, bi.c0, bi.horizon, bi.r_eff};
    // force densities on i and j: the pair force over each one's volume, so that the
    // forces V_i f_i and V_j f_j are opposite
    const double fi = law.force_density(bi, overlap);
    const double fj = same_density ? fi : law.force_density(bj, overlap);
    const double fpair = r > 0.0 ? fi / r : 0.0;
    const double fpair_j = r > 0.0 ? fj / r : 0.0;
    f[i][0] += delx * fpair;
    f[i][1] += dely * fpair;
    f[i][2] += delz * fpair;
    f[j][0] -= delx * fpair_j;
    f[j][1] -= dely * fpair_j;
    f[j][2] -= delz * fpair_j;
    if (EVFLAG) {
      // each node's half of the energy per its volume (pmb: as peri/pmb tallies it)
      const double evdwl_i = law.energy_density(bi, overlap, fi);
      const double evdwl_j = law.energy_density(bj, overlap, fj);
      if (eflag_global) out.eng += evdwl_i + evdwl_j;
      if (eflag_atom) {
        out.eatom[i] += evdwl_i;
        out.eatom[j] += evdwl_j;
      }
      if (vflag_either) {
        const double fv = fpair * vfrac[i];
        const double v[6] = {delx * delx * fv, dely * dely * fv, delz * delz * fv,
                             delx * dely * fv, delx * delz * fv, dely * delz * fv};
        if (vflag_global)
          for (int m = 0; m < 6; m++) out.virial[m] += v[m];
        if (vflag_atom)
          for (int m = 0; m < 6; m++) {
            out.vatom[i][m] += 0.5 * v[m];
            out.vatom[j][m] += 0.5 * v[m];
          }
      }
    }
  }
}

// the Hertz law's effective radius of two nodes: each a sphere of diameter its node spacing,
// R_eff = R_i R_j / (R_i + R_j) (dx / 4 for equal spacings dx)
double PairPDBond::contact_radius(double vi, double vj) const
{
  return pdfrac::effective_radius(0.5 * node_spacing(vi), 0.5 * node_spacing(vj));
}

void PairPDBond::set_contact_law(const pdfrac::ContactLaw *law)
{
  contact_law.law = law;
  contact = law ? 1 + pdfrac::contact_law_index(law) : CONTACT_NONE;
}

// after the settings of write_restart_settings: the law's coefficients, if it has any (a
// file from before there were laws with coefficients has contact 0 or 1, pmb: nothing)
void PairPDBond::write_contact_restart(FILE *fp)
{
  if (contact != CONTACT_NONE && contact_law.law->ncoeffs > 0)
    fwrite(contact_law.coeff, sizeof(double), contact_law.law->ncoeffs, fp);
}

void PairPDBond::read_contact_restart(FILE *fp)
{
  const pdfrac::ContactLaw *law = nullptr;
  if (contact != CONTACT_NONE) {
    law = pdfrac::contact_law_at(contact - 1);
    if (!law)
      error->all(FLERR, "Pair style pd/bond: restart file names contact law {} of {} known",
                 contact - 1, pdfrac::contact_law_names().size());
  }
  set_contact_law(law);
  if (!law || law->ncoeffs == 0) return;
  if (comm->me == 0)
    utils::sfread(FLERR, contact_law.coeff, sizeof(double), law->ncoeffs, fp, nullptr, error);
  MPI_Bcast(contact_law.coeff, law->ncoeffs, MPI_DOUBLE, 0, world);
}

/* ----------------------------------------------------------------------
   at every setup: the stable time step of the families, logged, and a warning when the
   time step exceeds it
------------------------------------------------------------------------- */

void PairPDBond::setup()
{
  check_fiber_bonds_have_a_lamina();
  // equal node volumes go into the bond coefficients
  double vrange[2] = {DBL_MAX, DBL_MAX};    // min V, -max V
  for (int i = 0; i < atom->nlocal; i++) {
    vrange[0] = MIN(vrange[0], atom->vfrac[i]);
    vrange[1] = MIN(vrange[1], -atom->vfrac[i]);
  }
  double vall[2];
  MPI_Allreduce(vrange, vall, 2, MPI_DOUBLE, MPI_MIN, world);
  uniform_volume = vall[0] == -vall[1];
  uniform_v = uniform_volume ? vall[0] : 1.0;
  update_bond_coefficients();

  all_alpha_zero = uniform_s00 = true;
  bool uniform_alpha = true;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) {
      if (alpha[i][j] != 0.0) all_alpha_zero = false;
      if (alpha[i][j] != alpha[1][1]) uniform_alpha = false;
      if (s00[i][j] != s00[1][1]) uniform_s00 = false;
    }
  // fiber bonds have their own s0 and no alpha
  uniform_pmb_alpha = uniform_s00 && uniform_alpha && alpha[1][1] > 0.0 && !any_lamina;
  // the rules of the LAMMPS versions agree except with type-dependent coefficients
  pmb_per_bond = PDFRAC_PMB_PER_BOND_S0 && compat_pmb && !uniform_pmb_alpha &&
                 !(uniform_s00 && all_alpha_zero);
  pmb_s00_min = DBL_MAX;
  pmb_alpha_max = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) {
      pmb_s00_min = MIN(pmb_s00_min, s00[i][j]);
      pmb_alpha_max = MAX(pmb_alpha_max, alpha[i][j]);
    }
  // the node s0 of a restart or of the previous run are used until a step recomputes them
  s0_track_next = true;
  s0_from_bonds = false;
  if (family->built()) families_were_built = true;
  // a pair_coeff, set density or set volume between runs changes the bound: the one of the
  // families as built is kept only while its inputs are the same
  const std::vector<double> inputs = stable_bound_inputs();
  if (!bound_inputs.empty() && inputs != bound_inputs && family->dt_reference > 0.0) {
    family->dt_reference = 0.0;
    if (comm->me == 0)
      utils::logmesg(lmp, "pd/bond: pair coefficients, node densities or volumes changed: stable "
                          "time step computed again from the intact bonds\n");
  }
  bound_inputs = inputs;
  dt_stable = stable_timestep(false);
  family->dt_stable = dt_stable;
  log_lamina_scaling();
  if (comm->me == 0 && !kernel_logged) {
    utils::logmesg(lmp, "pd/bond: bond kernel compiled for {} on this machine\n",
                   pdfrac::chunk_kernel_isa());
    kernel_logged = true;
  }
  if (update->whichflag == 1 && update->nsteps > 0 && !(update->dt > 0.0))
    error->all(FLERR,
               "Pair style pd/bond: timestep must be > 0 for a run, got {} (stable bound {:.6g}: "
               "timestep $(0.8*f_PD_FAMILY[3]))",
               update->dt, dt_stable);
  if (comm->me != 0 || update->whichflag != 1 || dt_stable <= 0.0) return;
  const double ratio = update->dt / dt_stable;
  utils::logmesg(lmp,
                 "pd/bond: stable time step (Silling-Askari) {:.6g}, timestep {:.6g} = {:.3g} "
                 "of it\n",
                 dt_stable, update->dt, ratio);
  // (a run 0 that only measures the bound takes no step)
  if (ratio > 1.0 && update->nsteps > 0)
    error->warning(FLERR,
                   "Pair style pd/bond: timestep {:.6g} exceeds the stable bound {:.6g} by a "
                   "factor {:.3g}; the run may become unstable",
                   update->dt, dt_stable, ratio);
}

// fiber bonds exist once a lamina type built them: its type must still be a lamina (an
// isotropic pair_coeff after the build would leave them without stiffness or strength)
void PairPDBond::check_fiber_bonds_have_a_lamina()
{
  if (!family || !family->built() || !family->has_fibers()) return;
  int bad = 0;
  if (family->table_storage()) {
    for (const auto &g : family->geometry_table())
      if (g.kind == BOND_FIBER && !(cfiber[g.itype][g.jtype] > 0.0)) bad = MAX(bad, g.itype);
  } else {
    family->ensure_local();
    const int *type = atom->type;
    for (int i = 0; i < atom->nlocal; i++)
      for (int b = 0; b < family->nbond[i]; b++)
        if (family->kind(i, b) == BOND_FIBER &&
            !(cfiber[type[i]][type[(int) family->partner[i][b]]] > 0.0))
          bad = MAX(bad, type[i]);
  }
  int bad_all = 0;
  MPI_Allreduce(&bad, &bad_all, 1, MPI_INT, MPI_MAX, world);
  if (bad_all)
    error->all(FLERR,
               "Pair style pd/bond: type {} has fiber bonds from its lamina pair_coeff, but is "
               "no longer a lamina type; give its lamina pair_coeff again (or a new pair_style "
               "to build new families)",
               bad_all);
}

// every input of the stable bound but the bonds: micromoduli, densities, volumes
std::vector<double> PairPDBond::stable_bound_inputs()
{
  std::vector<double> in;
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      in.push_back(c0[i][j]);
      in.push_back(cfiber[i][j]);
    }
  // per node (ID, density, volume), combined by XOR: exact and independent of the order of
  // the nodes over ranks
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  auto bits = [](double v) {
    std::uint64_t u;
    memcpy(&u, &v, sizeof(u));
    return u;
  };
  std::uint64_t mine = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const std::uint64_t t = mix((std::uint64_t) atom->tag[i]);
    mine ^= mix(t ^ bits(atom->rmass[i])) ^ mix(mix(t) ^ bits(atom->vfrac[i]));
  }
  MPI_Allreduce(&mine, &all, 1, MPI_UINT64_T, MPI_BXOR, world);
  in.push_back((double) (all >> 32));
  in.push_back((double) (all & 0xffffffffULL));
  in.push_back(force->ftm2v);
  return in;
}

double PairPDBond::stable_timestep(bool intact_only)
{
  if (!family || !family->built()) return 0.0;
  // broken bonds leave the families: the bound of the families as built is kept
  if (!intact_only && family->dt_reference > 0.0) return family->dt_reference;
  if (atom->nmax > nmax_stiffness) {
    memory->destroy(stiffness);
    nmax_stiffness = atom->nmax;
    memory->create(stiffness, nmax_stiffness, "pair:stiffness");
  }
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  family->sum_over_bonds(stiffness, [&](int i, int j, int b) {
    return bond_stiffness(type[i], type[j], family->kind(i, b)) * family->weight(i, b) /
           family->r0(i, b);
  });
  double dtmin = DBL_MAX;
  // a = ftm2v f / rho in the unit style
  const double ftm2v = force->ftm2v;
  for (int i = 0; i < nlocal; i++)
    if (stiffness[i] > 0.0) dtmin = MIN(dtmin, sqrt(2.0 * atom->rmass[i] / (ftm2v * stiffness[i])));
  double all;
  MPI_Allreduce(&dtmin, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  all = all == DBL_MAX ? 0.0 : all;
  if (!intact_only) family->dt_reference = all;
  return all;
}

// the energy ledger's terms, in energy units: node i's bonds hold V_i V_j c w s^2 r0 / 2,
// half of it counted on each end
double PairPDBond::elastic_energy()
{
  if (!family || !family->built()) return 0.0;
  const int nlocal = atom->nlocal;
  std::vector<double> half(atom->nmax, 0.0);
  double **x = atom->x;
  const int *type = atom->type;
  family->sum_over_bonds(half.data(), [&](int i, int j, int b) {
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double r0 = family->r0(i, b);
    const double s = (sqrt(dx * dx + dy * dy + dz * dz) - r0) / r0;
    return 0.25 * PDFRAC_NS::bond_coefficient(*this, *family, type, i, j, b) * s * s * r0;
  });
  double sum = 0.0;
  for (int i = 0; i < nlocal; i++) sum += half[i] * atom->vfrac[i];
  return sum;
}

// the energy U(d - r) of the contact law over the pairs in contact (pmb: peri/pmb's force
// density 15 c0 V_j (d - r) / delta on both nodes derives from 15 c0 V_i V_j (d - r)^2 /
// (2 delta) when the volumes are equal)
double PairPDBond::contact_energy()
{
  if (contact == CONTACT_NONE) return 0.0;
  double **x = atom->x;
  const double *vfrac = atom->vfrac;
  const int *type = atom->type;
  const pdfrac::ContactLaw &law = *contact_law.law;
  double sum = 0.0;
  for (const auto &p : contact_pairs) {
    const double dx = x[p.i][0] - x[p.j][0], dy = x[p.i][1] - x[p.j][1], dz = x[p.i][2] - x[p.j][2];
    const double r = sqrt(dx * dx + dy * dy + dz * dz);
    if (r >= p.d) continue;
    const int it = type[p.i], jt = type[p.j];
    pdfrac::ContactBodies b{vfrac[p.i], vfrac[p.j], c0[it][jt], delta[it][jt], 0.0};
    if (law.uses_radius) b.r_eff = contact_radius(b.vi, b.vj);
    sum += law.energy(contact_law.coeff, b, p.d - r);
  }
  return sum;
}

/* ----------------------------------------------------------------------
   choice of the loop: law, geometry storage, dimension, energy/virial
------------------------------------------------------------------------- */

namespace {
// geometry of bond b of node i from the family's table
struct TableGeometry {
  const PairPDBond::BondCoef *coefs;
  const std::uint16_t *const *index;
  typedef const std::uint16_t *Row;    // 2 x table entry + no-fail bit = coefficient entry
  Row row(int i) const { return index[i]; }
  const PairPDBond::BondCoef &get(Row row, int b, int, int) const { return coefs[row[b]]; }
};

// geometry stored per bond (node sets with too many distinct bonds for the table)
struct DirectGeometry {
  const double *const *r0;
  const double *const *weight;
  const unsigned char *const *flags;
  double *const *c[2];     // by bond kind: matrix c0, fiber c0
  double *const *s0[2];    // and critical stretch
  double *const *alpha;    // (fiber bonds: zero)
  const int *type;
  double v;    // the volume of every node, if they are equal
  struct Row {
    const double *r0, *weight;
    const unsigned char *flags;
  };
  Row row(int i) const { return {r0[i], weight[i], flags[i]}; }
  PairPDBond::BondCoef get(const Row &row, int b, int itype, int j) const
  {
    const int jtype = type[j];
    const double r = row.r0[b], w = row.weight[b];
    // the kind selects a table, no branch
    const int kind = (row.flags[b] & FixPDFamily::DIRECT_FIBER) ? 1 : 0;
    const double cij = c[kind][itype][jtype];
    return {1.0 / r,
            cij * w,
            cij * w * v,
            s0[kind][itype][jtype],
            alpha[itype][jtype],
            r,
            w,
            (row.flags[b] & FixPDFamily::DIRECT_NOFAIL) != 0,
            (unsigned char) kind};
  }
};
}    // namespace

// the one place where a registered law becomes its loop (serial and threads alike)
struct PairPDBond::LawLoop {
  PairPDBond *pair;
  int ifrom, ito;
  LoopOutput *out;
  template <class Law> void run() { pair->bond_loop_law<Law>(ifrom, ito, *out); }
};

void PairPDBond::bond_loop(int ifrom, int ito, LoopOutput &out)
{
  LawLoop loop{this, ifrom, ito, &out};
  pdfrac::with_damage_law(*step_law, loop);
}

template <class Law> void PairPDBond::bond_loop_law(int ifrom, int ito, LoopOutput &out)
{
  if (family->table_storage()) {
    const TableGeometry geometry{coefs.data(), family->geometry_index()};
    bond_loop_geometry<Law>(ifrom, ito, out, geometry);
  } else {
    const DirectGeometry geometry{family->direct_r0(),
                                  family->direct_weight(),
                                  family->direct_flags(),
                                  {c0, cfiber},
                                  {s00, s0fiber},
                                  alpha,
                                  atom->type,
                                  uniform_v};
    bond_loop_geometry<Law>(ifrom, ito, out, geometry);
  }
}

template <class Law, class Geometry>
void PairPDBond::bond_loop_geometry(int ifrom, int ito, LoopOutput &out, const Geometry &geometry)
{
  // the common case without branches in the loop: equal volumes, no energy/virial
  if (uniform_volume && !evflag) {
    if (domain->dimension == 2)
      eval<2, Law, Geometry, 0, 1>(ifrom, ito, out, geometry);
    else
      eval<3, Law, Geometry, 0, 1>(ifrom, ito, out, geometry);
  } else if (domain->dimension == 2) {
    if (evflag)
      eval<2, Law, Geometry, 1, 0>(ifrom, ito, out, geometry);
    else
      eval<2, Law, Geometry, 0, 0>(ifrom, ito, out, geometry);
  } else {
    if (evflag)
      eval<3, Law, Geometry, 1, 0>(ifrom, ito, out, geometry);
    else
      eval<3, Law, Geometry, 0, 0>(ifrom, ito, out, geometry);
  }
}

/* ----------------------------------------------------------------------
   the bond loop. Force densities: f_i += c w s V_j e, f_j -= c w s V_i e
   (w: partial volume x kernel shape, e = (x_j - x_i)/r). Energy: W_i gets w omega V_j / 2
   with omega = c s^2 r0 / 2; the virial is that of the bond force times V_i V_j.
   Per node, chunks of intact bonds are gathered (scalar), their stretches and forces
   computed by a vectorised kernel (src/core/bond_kernel.h), and scattered (scalar).
------------------------------------------------------------------------- */

namespace {
// what the gather of one node's chunk reads (set per loop, xi/s0row/vi per node)
struct GatherInput {
  const double *x;
  const tagint *pj;
  const double *phi;       // node damage at the previous step (laws that use it)
  const tagint *tag;       // node IDs
  const double *values;    // the law's values
  const double *vfrac;
  double xi, yi, zi;
  int i, itype;
  // the node state a law's threshold may ask for
  double damage(int n) const { return phi[n]; }
  std::uint64_t id(int n) const { return (std::uint64_t) tag[n]; }
};

// gather and scatter are functions of their own: inlined into the node loop, the
// accumulators of the scatter were spilled to the stack (a chain through memory per bond)
template <int DIM, class Law, class Geometry, int UNIFORM>
PDFRAC_NOINLINE int gather_chunk(const GatherInput &in, const Geometry &geometry,
                                 const typename Geometry::Row &row, int b0, int b1,
                                 pdfrac::BondChunk &__restrict ch, double *__restrict vj)
{
  const double *__restrict const x = in.x;
  const tagint *__restrict const pj = in.pj;
  const double xi = in.xi, yi = in.yi, zi = in.zi;
  int m = 0;
  for (int b = b0; b < b1; b++) {
    const int j = (int) pj[b];
    const long o = 3 * (long) j;
    const PairPDBond::BondCoef &e = geometry.get(row, b, in.itype, j);
    ch.dx[m] = x[o] - xi;
    ch.dy[m] = x[o + 1] - yi;
    if (DIM == 3) ch.dz[m] = x[o + 2] - zi;
    ch.inv_r0[m] = e.inv_r0;
    ch.coef[m] = UNIFORM ? e.coef_v : e.coef;
    // (peri/pmb order: one threshold for the node's row, given to the kernel)
    if (Law::breaks_before_force) {
      // (computed for every bond, so that what it reads of the node and the law's values
      // can be read once before the loop)
      const double threshold = Law::threshold(in.values, e.s0, in, in.i, j, e.kind);
      ch.s0[m] = e.nofail ? pdfrac::BondChunk::kNever : threshold;
    }
    if (Law::tracks_node_s0 && !Law::tracks_min_stretch) {
      ch.s00[m] = e.s0;
      ch.alpha[m] = e.alpha;
    }
    if (!UNIFORM) vj[m] = in.vfrac[j];
    m++;
  }
  return m;
}

// f_i += F, f_j -= F for the chunk's bonds pj (times the other node's volume unless the
// volumes are in the coefficients); returns the sum for node i in fi. The partners' side
// goes to their rows of four in acc (force, and in lane 3 the running max that sets the
// next s0 when TRACK): one cache line per partner, where f and a separate array of s0 take
// two. TRACK (peri/pmb with alpha): each node's next s0 is the max of s00 - alpha s over
// both ends of its bonds (1), or, with one s00 and alpha for all bonds, the max of -s that
// sets it (2)
template <int DIM, int UNIFORM, int TRACK>
PDFRAC_NOINLINE void scatter_chunk(int m, const pdfrac::BondChunk &__restrict ch,
                                   const tagint *__restrict pj, const double *__restrict vj,
                                   double vi, double *__restrict acc, double *__restrict fi,
                                   double *__restrict s0next_i)
{
  double sx = 0.0, sy = 0.0, sz = 0.0, smax = TRACK ? *s0next_i : 0.0;
  for (int q = 0; q < m; q++) {
    double *__restrict const aj = acc + 4 * (long) pj[q];
    const double wi = UNIFORM ? 1.0 : vj[q], wj = UNIFORM ? 1.0 : vi;
    sx += ch.fx[q] * wi;
    sy += ch.fy[q] * wi;
    aj[0] -= ch.fx[q] * wj;
    aj[1] -= ch.fy[q] * wj;
    if (DIM == 3) {
      sz += ch.fz[q] * wi;
      aj[2] -= ch.fz[q] * wj;
    }
    if (TRACK) {
      const double cand =
          TRACK == 2 ? -ch.stretch[q]
                     : PmbCriticalStretch::node_s0_candidate(ch.s00[q], ch.alpha[q], ch.stretch[q]);
      smax = MAX(smax, cand);
      aj[3] = MAX(aj[3], cand);
    }
  }
  fi[0] += sx;
  fi[1] += sy;
  fi[2] += sz;
  if (TRACK) *s0next_i = smax;
}
}    // namespace

template <int DIM, class Law, class Geometry, int EVFLAG, int UNIFORM>
void PairPDBond::eval(int ifrom, int ito, LoopOutput &out, const Geometry &geometry)
{
  constexpr int K = pdfrac::BondChunk::kSize;
  constexpr bool kTracksS0 = Law::tracks_node_s0;
  constexpr bool kPmbOrder = !Law::breaks_before_force;
  // the law's test after the force (peri/pmb's order; never called for the other laws)
  typedef typename std::conditional<kPmbOrder, Law, PmbCriticalStretch>::type AfterForce;
  const double *__restrict const x = atom->x[0];
  double *__restrict const f = out.f[0];
  const double *__restrict const vfrac = atom->vfrac;
  const double *__restrict const s0node = atom->s0;
  const int *const type = atom->type;
  const int *const nbond = family->nbond;
  const tagint *const *const partner = family->partner;
  const bool may_break_pmb = !family->fresh;
  // UNIFORM: the volumes are equal and in the coefficients; otherwise the loop may still
  // find them equal (with energy/virial) and fold them the same way
  const bool uniform = UNIFORM || uniform_volume;
  const bool s00_threshold = threshold_is_s00;
  double *__restrict const s0next = out.s0next;
  double *__restrict const intact = out.intact;

  // the partners' sums, in rows of four per node (see scatter_chunk), folded in at the end
  const int nall = atom->nlocal + atom->nghost;
  double *__restrict const acc = out.partner;
  const int rows_first = out.rows_first, rows_last = out.rows_last >= 0 ? out.rows_last : nall;
  for (int j = rows_first; j < rows_last; j++) {
    acc[4 * j] = acc[4 * j + 1] = acc[4 * j + 2] = 0.0;
    acc[4 * j + 3] = kTracksS0 ? s0next[j] : 0.0;
  }
  // each row's bonds [first_of[i], end_of[i]): all of them, or a thread's part
  const int *__restrict const first_of = out.first_of ? out.first_of : no_bonds_before.data();
  const int *__restrict const end_of = out.end_of ? out.end_of : nbond;
  GatherInput gin;
  gin.x = x;
  gin.phi = node_damage;
  gin.tag = atom->tag;
  gin.values = damage_values;
  gin.vfrac = vfrac;
  // peri/pmb order with node s0: the kernel tests the bonds of node i against
  // min(s0_i, smallest s0 of any node), below which none of them can break; the few above
  // are tested against min(s0_i, s0_j) (and for no-fail) here
  const bool exact_s0_later = kPmbOrder && may_break_pmb && !s00_threshold;
  // the per-bond rule (LAMMPS 4 Jul 2026 on, type-dependent s00 or alpha): the bonds of i
  // break only above s00_min - alpha_max max(0, smin_i, largest smin of any node)
  const bool per_bond = exact_s0_later && pmb_per_bond;
  const double *__restrict const sminnode =
      per_bond ? PDFRAC_COMPAT::pmb_node_min_stretch(atom) : nullptr;
  double s0_floor = DBL_MAX, smin_ceiling = 0.0;
  if (per_bond) {
    for (int j = 0; j < nall; j++) smin_ceiling = MAX(smin_ceiling, sminnode[j]);
  } else if (exact_s0_later) {
    // four running minima: one would wait for each comparison before the next
    double m[4] = {DBL_MAX, DBL_MAX, DBL_MAX, DBL_MAX};
    int j = 0;
    for (; j + 3 < nall; j += 4)
      for (int k = 0; k < 4; k++) m[k] = MIN(m[k], s0node[j + k]);
    for (; j < nall; j++) m[0] = MIN(m[0], s0node[j]);
    s0_floor = MIN(MIN(m[0], m[1]), MIN(m[2], m[3]));
  }
  // (compat pmb has no fiber bonds: with s00_threshold every bond's s0 is s00)
  const double s0_uniform = s00[1][1];
  pdfrac::BondChunk ch;
  ch.clear();
  std::vector<int> gone_buffer(MAX(family->maxbond, 1));
  int *const gone_bonds = gone_buffer.data();
  int ngone = 0;
  double vj[K];
  double eng = 0.0;
  double vir[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  bigint nbreak = 0;
  double eng_broken = 0.0;

  const int *const rows = out.rows;
  for (int k = ifrom; k < ito; k++) {
    const int i = rows ? rows[k] : k;
    const int first = first_of[i], n = end_of[i];
    if (n == first) continue;
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = DIM == 3 ? x[3 * i + 2] : 0.0;
    const double vi = vfrac[i];
    const int itype = type[i];
    const tagint *__restrict const pj = partner[i];
    const typename Geometry::Row grow = geometry.row(i);
    const double s0i = kPmbOrder ? s0node[i] : 0.0;
    double fi[3] = {0.0, 0.0, 0.0};
    double s0next_i = kTracksS0 ? acc[4 * i + 3] : 0.0;
    double intact_i = 0.0;
    gin.pj = pj;
    gin.xi = xi;
    gin.yi = yi;
    gin.zi = zi;
    const double smin_i = per_bond ? sminnode[i] : 0.0;
    const double s0row = !may_break_pmb  ? pdfrac::BondChunk::kNever
                         : s00_threshold ? s0_uniform
                         : per_bond      ? pmb_s00_min - pmb_alpha_max * MAX(smin_i, smin_ceiling)
                                         : MIN(s0i, s0_floor);
    gin.i = i;
    gin.itype = itype;

    for (int b0 = first; b0 < n; b0 += K) {
      const int b1 = MIN(b0 + K, n);
      const int m = uniform
                        ? gather_chunk<DIM, Law, Geometry, 1>(gin, geometry, grow, b0, b1, ch, vj)
                        : gather_chunk<DIM, Law, Geometry, 0>(gin, geometry, grow, b0, b1, ch, vj);
      if (m == 0) continue;

      // stretch and force: the vectorised kernel
      const int m8 = ch.padded(m);
      // (peri/pmb order: the bonds that may break)
      const int nb = Law::breaks_before_force ? pdfrac::chunk_critical_stretch(m8, ch)
                                              : pdfrac::chunk_pmb_stretch(m8, ch, s0row);

      constexpr int kTrack = kTracksS0 ? (Law::tracks_min_stretch ? 2 : 1) : 0;
      if (uniform)
        scatter_chunk<DIM, 1, kTrack>(m, ch, pj + b0, vj, vi, acc, fi, &s0next_i);
      else
        scatter_chunk<DIM, 0, kTrack>(m, ch, pj + b0, vj, vi, acc, fi, &s0next_i);

      // bookkeeping that only some laws and steps need
      if (Law::uses_damage || EVFLAG || nb) {
        for (int q = 0; q < m; q++) {
          const int b = b0 + q;
          const int j = (int) pj[b];
          const double s = ch.stretch[q];
          const PairPDBond::BondCoef &e = geometry.get(grow, b, itype, j);
          const bool over = kPmbOrder ? s > s0row && !e.nofail &&
                                            (!exact_s0_later ||
                                             (per_bond ? AfterForce::breaks_per_bond(
                                                             s, e.s0, e.alpha, smin_i, sminnode[j])
                                                       : AfterForce::breaks(s, s0i, s0node[j])))
                                      : Law::breaks(s, ch.s0[q]);
          nbreak += over ? 1 : 0;
          const double vjq = uniform ? vi : vj[q];
          if (over) {
            gone_bonds[ngone++] = b;
            eng_broken += 0.5 * e.coef * s * s * e.r0 * vi * vjq;
            if (out.broken_events) {
              // force densities c w s V e_ij on i, the opposite with V_i on j, e_ij toward j
              const double *xj = x + 3 * j;
              const double d[3] = {xj[0] - xi, xj[1] - yi, DIM == 3 ? xj[2] - zi : 0.0};
              const double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
              const double a = r > 0.0 ? e.coef * s / r : 0.0;
              const double ev[8] = {(double) i,     (double) j,     a * vjq * d[0], a * vjq * d[1],
                                    a * vjq * d[2], -a * vi * d[0], -a * vi * d[1], -a * vi * d[2]};
              out.broken_events->insert(out.broken_events->end(), ev, ev + 8);
            }
          }
          const bool gone = Law::breaks_before_force && over;    // carries no force
          if (Law::uses_damage && !gone) {
            intact_i += e.weight * vjq;
            intact[j] += e.weight * vi;
          }
          if (EVFLAG && !gone) {
            const double omega_half = 0.25 * e.coef * s * s * e.r0;    // per unit volume
            if (eflag_global) eng += omega_half * (vjq + vi);
            if (eflag_atom) {
              out.eatom[i] += omega_half * vjq;
              out.eatom[j] += omega_half * vi;
            }
            if (vflag_either) {
              // fx = del coef s / r (times V when uniform): the pair force is fx V_i V_j
              const double scale = -(uniform ? vi : vi * vjq);
              const double fxq = ch.fx[q] * scale, fyq = ch.fy[q] * scale;
              const double fzq = DIM == 3 ? ch.fz[q] * scale : 0.0;
              const double dxq = ch.dx[q], dyq = ch.dy[q], dzq = DIM == 3 ? ch.dz[q] : 0.0;
              const double v[6] = {dxq * fxq, dyq * fyq, dzq * fzq,
                                   dxq * fyq, dxq * fzq, dyq * fzq};
              if (vflag_global)
                for (int k = 0; k < 6; k++) vir[k] += v[k];
              if (vflag_atom)
                for (int k = 0; k < 6; k++) {
                  out.vatom[i][k] += 0.5 * v[k];
                  out.vatom[j][k] += 0.5 * v[k];
                }
            }
          }
        }
      }
    }
    // broken bonds leave the row once all of it was seen
    if (ngone) {
      if (out.broken_later)
        for (int k = 0; k < ngone; k++) out.broken_later->emplace_back(i, gone_bonds[k]);
      else
        family->remove_bonds(i, gone_bonds, ngone);
      ngone = 0;
    }
    if (kTracksS0) acc[4 * i + 3] = MAX(acc[4 * i + 3], s0next_i);
    if (Law::uses_damage) intact[i] += intact_i;
    f[3 * i] += fi[0];
    f[3 * i + 1] += fi[1];
    if (DIM == 3) f[3 * i + 2] += fi[2];
    if (!std::isfinite(fi[0] + fi[1] + fi[2]) && !out.nonfinite) out.nonfinite = atom->tag[i];
  }
  for (int j = rows_first; j < rows_last; j++) {
    f[3 * j] += acc[4 * j];
    f[3 * j + 1] += acc[4 * j + 1];
    if (DIM == 3) f[3 * j + 2] += acc[4 * j + 2];
    if (kTracksS0) s0next[j] = acc[4 * j + 3];
  }
  out.eng += eng;
  for (int k = 0; k < 6; k++) out.virial[k] += vir[k];
  out.nbreak += nbreak;
  out.eng_broken += eng_broken;
}

/* ----------------------------------------------------------------------
   damage of every node after this step's breaking, for the next step's thresholds
------------------------------------------------------------------------- */

void PairPDBond::grow_damage_arrays()
{
  if (atom->nmax <= nmax_damage) return;
  // grown, not re-created: the damage of the previous step must survive
  memory->grow(node_damage, atom->nmax, "pair:node_damage");
  memory->grow(intact_now, atom->nmax, "pair:intact_now");
  for (int i = nmax_damage; i < atom->nmax; i++) node_damage[i] = 0.0;
  nmax_damage = atom->nmax;
}

void PairPDBond::recount_node_damage()
{
  family->sum_over_bonds(intact_now, [&](int i, int, int b) { return family->weight(i, b); });
  finish_node_damage();
}

// this step's intact family volumes, summed in the bond loop, to damage on every node
void PairPDBond::update_node_damage()
{
  family->reverse_sum_array(intact_now);
  finish_node_damage();
}

void PairPDBond::finish_node_damage()
{
  const double *v0 = family->vfamily0;
  for (int i = 0; i < atom->nlocal; i++)
    node_damage[i] = v0[i] > 0.0 ? 1.0 - intact_now[i] / v0[i] : 0.0;
  family->forward_array(node_damage, 1);
}

// peri/pmb mode: each node's next critical stretch is the max over both ends of its bonds
int PairPDBond::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  if (reverse_broken) {
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 3; k++) buf[m++] = broken_f[3 * (size_t) i + k];
    return m;
  }
  for (int i = first; i < first + n; i++) buf[m++] = s0_new[i];
  return m;
}

void PairPDBond::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (reverse_broken) {
    for (int k = 0; k < n; k++)
      for (int c = 0; c < 3; c++) broken_f[3 * (size_t) list[k] + c] += buf[3 * k + c];
    return;
  }
  for (int k = 0; k < n; k++) s0_new[list[k]] = MAX(s0_new[list[k]], buf[k]);
}

// the force densities of the bonds that broke in this step, summed onto their owned nodes
// (any_broke: on some rank, the same on all)
void PairPDBond::gather_broken_forces(bool any_broke)
{
  broke_now = any_broke;
  if (!any_broke) {
    broken_events.clear();
    return;
  }
  const size_t nall = (size_t) atom->nlocal + atom->nghost;
  broken_f.assign(3 * MAX(nall, (size_t) atom->nmax), 0.0);
  for (size_t e = 0; e + 8 <= broken_events.size(); e += 8) {
    const size_t i = (size_t) broken_events[e], j = (size_t) broken_events[e + 1];
    for (int k = 0; k < 3; k++) {
      broken_f[3 * i + k] += broken_events[e + 2 + k];
      broken_f[3 * j + k] += broken_events[e + 5 + k];
    }
  }
  broken_events.clear();
  reverse_broken = true;
  PDFRAC_COMPAT::reverse_comm(comm, this);
  reverse_broken = false;
}

void *PairPDBond::extract(const char *str, int &dim)
{
  // the ghosts whose contact slack is counted every step (tests)
  if (strcmp(str, "contact_counted_ghosts") == 0) {
    contact_counted_ghosts_count =
        contact_box_fixed ? (double) contact_counted_ghosts.size() : (double) atom->nghost;
    dim = 0;
    return (void *) &contact_counted_ghosts_count;
  }
  dim = 2;
  if (strcmp(str, "c0") == 0) return (void *) c0;
  if (strcmp(str, "s0") == 0) return (void *) s00;
  if (strcmp(str, "delta") == 0) return (void *) delta;
  if (strcmp(str, "c0_fiber") == 0) return (void *) cfiber;
  if (strcmp(str, "s0_fiber") == 0) return (void *) s0fiber;
  // the bulk scaling factors of the lamina bonds, per scaling class (class t - 1: type t
  // with its pair_coeff angle), found when the families were built
  dim = 1;
  if (strcmp(str, "lamina_scale_matrix") == 0 && !bulk_scale[0].empty())
    return (void *) bulk_scale[0].data();
  if (strcmp(str, "lamina_scale_fiber") == 0 && !bulk_scale[1].empty())
    return (void *) bulk_scale[1].data();
  dim = 0;
  if (strcmp(str, "thickness") == 0) return (void *) &thickness;
  if (strcmp(str, "dt_stable") == 0) return (void *) &dt_stable;
  return nullptr;
}

double PairPDBond::memory_usage()
{
  double bytes = (double) (nmax + nmax_stiffness + 2 * nmax_damage) * sizeof(double);
  bytes += (double) coefs.capacity() * sizeof(BondCoef);
  bytes += (double) contact_pairs.capacity() * sizeof(ContactPair);
  bytes += (double) (contact_xref.capacity() + contact_slack_of.capacity()) * sizeof(double);
  bytes += (double) contact_ref_step.capacity() * sizeof(bigint);
  bytes += (double) contact_candidates.capacity() * sizeof(pdfrac::CandidatePair);
  bytes += (double) (contact_moved.capacity() * sizeof(int) + contact_is_moved.capacity());
  bytes += (double) contact_counted_ghosts.capacity() * sizeof(int);
  bytes += contact_search.bytes();
  for (const auto &rows : partner_store) bytes += (double) rows.capacity() * sizeof(double);
  return bytes;
}

/* ---------------------------------------------------------------------- */

void PairPDBond::write_restart_settings(FILE *fp)
{
  int kernel_index = 0;
  const auto names = pdfrac::kernel_names();
  for (size_t k = 0; k < names.size(); k++)
    if (names[k] == kernel->name) kernel_index = (int) k;
  int flags[5] = {static_cast<int>(model), static_cast<int>(volume_rule), compat_pmb ? 1 : 0,
                  kernel_index, contact};
  fwrite(flags, sizeof(int), 5, fp);
  fwrite(&thickness, sizeof(double), 1, fp);
  // storage + 16: a block of lamina types follows the type pairs; + 32: unstable warn; + 64:
  // the damage law follows (files without it have beta and phi_c of the law raised here)
  const bool raised = damage_law == &pdfrac::damage_law<DamageRaisedCriticalStretch>();
  const double more[4] = {
      surface ? 1.0 : 0.0, raised ? damage_values[0] : 0.0, raised ? damage_values[1] : 0.0,
      (double) (storage + (any_lamina ? 16 : 0) + (unstable_warn ? 32 : 0) + 64)};
  fwrite(more, sizeof(double), 4, fp);
  write_damage_law(fp);
  write_contact_restart(fp);
}

// the damage law by name, and its values
static constexpr int kLawNameSize = 32;

void PairPDBond::write_damage_law(FILE *fp)
{
  char name[kLawNameSize] = {0};
  std::strncpy(name, damage_law->name, kLawNameSize - 1);
  fwrite(name, sizeof(char), kLawNameSize, fp);
  fwrite(damage_values, sizeof(double), pdfrac::kMaxDamageParams, fp);
}

void PairPDBond::read_damage_law(FILE *fp)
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
    error->all(FLERR, "Pair style pd/bond: restart file names damage law '{}', expected one of: {}",
               name, names);
  }
}

void PairPDBond::read_restart_settings(FILE *fp)
{
  int flags[5];
  double more[4] = {0.0, 0.0, 0.0, 0.0};
  if (comm->me == 0) {
    utils::sfread(FLERR, flags, sizeof(int), 5, fp, nullptr, error);
    utils::sfread(FLERR, &thickness, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, more, sizeof(double), 4, fp, nullptr, error);
  }
  MPI_Bcast(flags, 5, MPI_INT, 0, world);
  MPI_Bcast(&thickness, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(more, 4, MPI_DOUBLE, 0, world);
  surface = more[0] != 0.0;
  const int packed = static_cast<int>(more[3]);
  storage = packed % 16;
  any_lamina = (packed / 16) % 2 == 1;
  unstable_warn = (packed / 32) % 2 == 1;
  if ((packed / 64) % 2 == 1)
    read_damage_law(fp);
  else {
    damage_law = &pdfrac::damage_law<DamageRaisedCriticalStretch>();
    std::fill(damage_values, damage_values + pdfrac::kMaxDamageParams, 0.0);
    damage_values[0] = more[1];
    damage_values[1] = more[2];
  }
  model = static_cast<pdfrac::Model>(flags[0]);
  volume_rule = static_cast<pdfrac::VolumeRule>(flags[1]);
  compat_pmb = flags[2] != 0;
  contact = flags[4];
  contact_set = true;
  read_contact_restart(fp);
  const auto names = pdfrac::kernel_names();
  if (flags[3] < 0 || flags[3] >= (int) names.size())
    error->all(FLERR, "Pair style pd/bond: restart file names kernel {} of {} known", flags[3],
               names.size());
  kernel = pdfrac::find_kernel(names[flags[3]]);
  model_set = true;
}

void PairPDBond::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&c0[i][j], sizeof(double), 1, fp);
        fwrite(&s00[i][j], sizeof(double), 1, fp);
        fwrite(&alpha[i][j], sizeof(double), 1, fp);
        fwrite(&delta[i][j], sizeof(double), 1, fp);
        fwrite(&youngs[i][j], sizeof(double), 1, fp);
        fwrite(&g0[i][j], sizeof(double), 1, fp);
      }
    }
  if (!any_lamina) return;
  const auto names = pdfrac::kernel_names();
  for (int i = 1; i <= atom->ntypes; i++) {
    const Lamina &l = lamina[i];
    double kernel_index = 0.0;
    for (size_t k = 0; k < names.size(); k++)
      if (l.kernel && names[k] == l.kernel->name) kernel_index = (double) k;
    // 1: the seed's scaling, 2: scaling moments (files before it have 1 and were built so)
    const double v[8] = {l.on ? (l.fit_moments ? 2.0 : 1.0) : 0.0, l.e11, l.e22, l.gm, l.gf, l.angle, l.band, kernel_index};
    fwrite(v, sizeof(double), 8, fp);
  }
}

void PairPDBond::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  const bool lamina_in_file = any_lamina;
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double v[6];
        if (me == 0) utils::sfread(FLERR, v, sizeof(double), 6, fp, nullptr, error);
        MPI_Bcast(v, 6, MPI_DOUBLE, 0, world);
        c0[i][j] = v[0];
        s00[i][j] = v[1];
        alpha[i][j] = v[2];
        delta[i][j] = v[3];
        youngs[i][j] = v[4];
        g0[i][j] = v[5];
      }
    }
  if (!lamina_in_file) return;
  const auto names = pdfrac::kernel_names();
  for (int i = 1; i <= atom->ntypes; i++) {
    double v[8];
    if (me == 0) utils::sfread(FLERR, v, sizeof(double), 8, fp, nullptr, error);
    MPI_Bcast(v, 8, MPI_DOUBLE, 0, world);
    if (v[0] == 0.0) continue;
    Lamina &l = lamina[i];
    l.on = true;
    l.fit_moments = v[0] > 1.5;
    l.e11 = v[1];
    l.e22 = v[2];
    l.gm = v[3];
    l.gf = v[4];
    l.angle = v[5];
    l.band = v[6];
    const int k = static_cast<int>(v[7]);
    if (k < 0 || k >= (int) names.size())
      error->all(FLERR,
                 "Pair style pd/bond: restart file names kernel {} of {} known for the "
                 "lamina of type {}",
                 k, names.size(), i);
    l.kernel = pdfrac::find_kernel(names[k]);
    set_lamina_constants(i);
  }
}
