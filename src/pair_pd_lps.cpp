/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/lps, the linear peridynamic solid
   (Silling, Epton, Weckner, Xu & Askari 2007; 2D: Le, Chan & Schwartz 2014). Each step
   first sums every node's dilatation over its intact bonds, then applies the bond forces
   of the force state (core/lps.h). The weighted volume m_i of each node is the family
   fix's sum over the family as built (kept when bonds break, as peri/lps does).
------------------------------------------------------------------------- */

#include "pair_pd_lps.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "core/cell_overlap.h"
#include "core/contact_law.h"
#include "core/kernel.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "force.h"
#include "math_const.h"
#include "memory.h"
#include "neighbor.h"
#include "pdfrac_compat.h"
#include "pdfrac_parse.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using MathConst::MY_PI;

static const char cite_pd_lps[] =
    "pair pd/lps (PDFRAC): doi:10.1007/s10659-007-9125-1\n\n"
    "@Article{Silling2007,\n"
    " author = {S. A. Silling and M. Epton and O. Weckner and J. Xu and E. Askari},\n"
    " title = {Peridynamic states and constitutive modeling},\n"
    " journal = {Journal of Elasticity}, year = 2007, volume = 88, pages = {151--184}\n}\n\n";

PairPDLPS::PairPDLPS(LAMMPS *lmp) :
    PairPD(lmp, "pd/lps"), influence(pdfrac::find_influence("inverse")),
    fracture_rule(pdfrac::LpsFractureRule::MadenciOterkus), poisson(nullptr), s00(nullptr),
    c_equivalent(nullptr), compat_lps(false), alpha(nullptr), contact_pmb_c0(nullptr),
    isotropy_cubic(false), ntypes_plus_one(1), theta(nullptr), nmax_theta(0),
    coef_version(-1), build_prd{0.0, 0.0, 0.0}, coef_box_version(-1)
{
  if (lmp->citeme) lmp->citeme->add(cite_pd_lps);
  build_settings_names =
      "model, influence, isotropy, volume rule, thickness, surface, storage, horizons and patch";
}

PairPDLPS::~PairPDLPS()
{
  if (copymode) return;
  if (allocated) {
    memory->destroy(poisson);
    memory->destroy(s00);
    memory->destroy(c_equivalent);
    memory->destroy(alpha);
    memory->destroy(contact_pmb_c0);
  }
  memory->destroy(theta);
}

void PairPDLPS::allocate()
{
  allocate_common();
  const int n = atom->ntypes;
  memory->create(poisson, n + 1, n + 1, "pair:poisson");
  memory->create(s00, n + 1, n + 1, "pair:s00");
  memory->create(c_equivalent, n + 1, n + 1, "pair:c_equivalent");
  memory->create(alpha, n + 1, n + 1, "pair:alpha");
  memory->create(contact_pmb_c0, n + 1, n + 1, "pair:contact_pmb_c0");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) alpha[i][j] = contact_pmb_c0[i][j] = 0.0;
  contact_c0 = c_equivalent;
  ntypes_plus_one = n + 1;
  moduli.assign((size_t) (n + 1) * (n + 1), pdfrac::LpsModuli{model, 3, 0.0, 0.0});
}

/* ----------------------------------------------------------------------
   keywords of pd/lps besides PairPD's: influence, fracture
------------------------------------------------------------------------- */

std::vector<std::string> PairPDLPS::setting_keywords() const
{
  return {"model",   "thickness", "volume",  "influence", "fracture", "contact",
          "surface", "damage",    "storage", "unstable",  "compat",   "isotropy"};
}

void PairPDLPS::reset_settings()
{
  PairPD::reset_settings();
  influence = pdfrac::find_influence("inverse");
  fracture_rule = pdfrac::LpsFractureRule::MadenciOterkus;
  compat_lps = false;
  isotropy_cubic = false;
}

// the bonds break at the critical stretch (Silling's law); the other laws of pd/bond are
// not derived for the state-based model
void PairPDLPS::check_settings()
{
  if (plain_damage_law() != &pdfrac::damage_law<pdfrac::CriticalStretch>())
    error->all(FLERR,
               "Pair style pd/lps: damage {} is not available for the state-based model; its "
               "bonds break at the critical stretch of pair_coeff",
               damage_law->name);
  check_compat_lps();
}

// compat lps: peri/lps's model (3D, its volume rule and influence function, its
// short-range force, the critical stretch of pair_coeff raw)
void PairPDLPS::check_compat_lps()
{
  if (!compat_lps) return;
  if (domain->dimension != 3)
    error->all(FLERR, "Pair style pd/lps: compat lps needs a 3D box (peri/lps has no 2D model)");
  if (model_set && model != pdfrac::Model::ThreeD)
    error->all(FLERR, "Pair style pd/lps: compat lps is 3D (peri/lps has no 2D model), not {}",
               pdfrac::model_name(model));
  if (volume_set && volume_rule != pdfrac::VolumeRule::PMB)
    error->all(FLERR, "Pair style pd/lps: compat lps uses volume pmb, not {}",
               pdfrac::volume_rule_name(volume_rule));
  if (std::string(influence->name) != "inverse")
    error->all(FLERR, "Pair style pd/lps: compat lps uses influence inverse, not {}",
               influence->name);
  if (surface)
    error->all(FLERR, "Pair style pd/lps: compat lps has no surface correction (peri/lps has "
                      "none); use surface none");
  if (isotropy_cubic)
    error->all(FLERR, "Pair style pd/lps: compat lps has no isotropy correction (peri/lps has "
                      "none); use isotropy none");
  volume_rule = pdfrac::VolumeRule::PMB;
  // peri/lps always has its short-range contact forces
  if (!contact_set) set_contact_law(pdfrac::find_contact_law(pdfrac::PmbContact::name()));
}

// peri/lps's weighted volume on a periodic box is not the model's: said once per run
void PairPDLPS::init_model()
{
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  if (compat_lps && periodic && comm->me == 0)
    error->warning(FLERR,
                   "Pair style pd/lps compat lps: on a periodic box peri/lps's weighted volume m "
                   "takes each bond across a periodic boundary at its unwrapped reference "
                   "length, so the nodes within delta of that boundary get a wrong m and "
                   "dilatation; compat lps reproduces this, compat none does not");
}

std::vector<double> PairPDLPS::build_settings() const
{
  std::vector<double> v = PairPD::build_settings();
  const auto names = pdfrac::influence_names();
  for (size_t k = 0; k < names.size(); k++)
    if (names[k] == influence->name) v.push_back((double) k);
  v.push_back(isotropy_cubic ? 1.0 : 0.0);
  return v;
}

int PairPDLPS::parse_setting(const std::string &key, int iarg, int narg, char **arg)
{
  if (key != "influence" && key != "fracture" && key != "compat" && key != "isotropy") {
    if (key == "surface" && iarg + 1 < narg && std::string(arg[iarg + 1]) == "energy")
      error->all(FLERR, "Pair style pd/lps: surface energy is not available for the state-based "
                        "model (the weighted volume of a cut family already accounts for the "
                        "surface in the dilatation); use surface none");
    return PairPD::parse_setting(key, iarg, narg, arg);
  }
  if (iarg + 2 > narg) error->all(FLERR, "Pair style pd/lps: keyword '{}' needs a value", key);
  const std::string val = arg[iarg + 1];
  if (key == "influence") {
    influence = pdfrac::find_influence(val);
    if (!influence) {
      std::string names;
      for (const auto &n : pdfrac::influence_names()) names += (names.empty() ? "" : ", ") + n;
      error->all(FLERR, "Pair style pd/lps: unknown influence function '{}', expected one of: {}",
                 val, names);
    }
  } else if (key == "isotropy") {
    if (val == "cubic")
      isotropy_cubic = true;
    else if (val == "none")
      isotropy_cubic = false;
    else
      error->all(FLERR, "Pair style pd/lps: unknown isotropy '{}', expected cubic or none", val);
  } else if (key == "compat") {
    if (val == "lps")
      compat_lps = true;
    else if (val == "none")
      compat_lps = false;
    else
      error->all(FLERR, "Pair style pd/lps: unknown compat mode '{}', expected lps or none", val);
  } else {
    if (val == "madenci")
      fracture_rule = pdfrac::LpsFractureRule::MadenciOterkus;
    else if (val == "separated")
      fracture_rule = pdfrac::LpsFractureRule::SeparatedState;
    else
      error->all(FLERR,
                 "Pair style pd/lps: unknown fracture rule '{}', expected madenci or separated",
                 val);
  }
  return 2;
}

/* ----------------------------------------------------------------------
   pair_coeff I J E nu G0 delta
   pair_coeff I J raw K G delta s0 [alpha]   (peri/lps's numbers: bulk and shear modulus;
                                              alpha needs compat lps)
------------------------------------------------------------------------- */

void PairPDLPS::coeff(int narg, char **arg)
{
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  if (narg < 2)
    error->all(FLERR,
               "Pair coeff pd/lps: expected 'I J E nu G0 delta' or 'I J raw K G delta s0', "
               "got {} arguments",
               narg);
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const bool raw = narg > 2 && strcmp(arg[2], "raw") == 0;
  if ((raw && narg != 7 && narg != 8) || (!raw && narg != 6))
    error->all(FLERR,
               "Pair coeff pd/lps: expected 'I J E nu G0 delta' or 'I J raw K G delta s0 "
               "[alpha]', got {} arguments",
               narg);
  check_model_fits_dimension();
  const std::string cmd = raw ? "Pair coeff pd/lps raw" : "Pair coeff pd/lps";
  pdfrac::LpsModuli m;
  double nu = 0.0, delta_one = 0.0, s0_one = 0.0, youngs_one = 0.0, g0_one = 0.0;
  double alpha_one = 0.0;
  if (raw) {
    const double bulk = pdfrac::finite_numeric(FLERR, arg[3], lmp, cmd, "bulk modulus K");
    const double shear = pdfrac::finite_numeric(FLERR, arg[4], lmp, cmd, "shear modulus G");
    delta_one = pdfrac::finite_numeric(FLERR, arg[5], lmp, cmd, "horizon delta");
    s0_one = pdfrac::finite_numeric(FLERR, arg[6], lmp, cmd, "s0");
    if (!(bulk > 0.0)) error->all(FLERR, "{}: bulk modulus K must be > 0, got {}", cmd, arg[3]);
    if (!(shear > 0.0)) error->all(FLERR, "{}: shear modulus G must be > 0, got {}", cmd, arg[4]);
    if (!(s0_one > 0.0)) error->all(FLERR, "{}: s0 must be > 0, got {}", cmd, arg[6]);
    if (narg == 8) alpha_one = pdfrac::finite_numeric(FLERR, arg[7], lmp, cmd, "alpha");
    if (alpha_one != 0.0 && !compat_lps)
      error->all(FLERR, "{}: alpha = {} needs pair_style pd/lps compat lps", cmd, arg[7]);
    if (alpha_one < 0.0) error->all(FLERR, "{}: alpha must be >= 0, got {}", cmd, arg[7]);
    m = pdfrac::lps_moduli_from_bulk_shear(model, bulk / force->nktv2p, shear / force->nktv2p);
    nu = (3.0 * bulk - 2.0 * shear) / (2.0 * (3.0 * bulk + shear));
  } else {
    youngs_one = pdfrac::finite_numeric(FLERR, arg[2], lmp, cmd, "Young's modulus E");
    nu = pdfrac::finite_numeric(FLERR, arg[3], lmp, cmd, "Poisson's ratio nu");
    g0_one = pdfrac::finite_numeric(FLERR, arg[4], lmp, cmd, "fracture energy G0");
    delta_one = pdfrac::finite_numeric(FLERR, arg[5], lmp, cmd, "horizon delta");
    if (!(youngs_one > 0.0))
      error->all(FLERR, "{}: Young's modulus E must be > 0, got {}", cmd, arg[2]);
    if (!pdfrac::lps_poisson_admissible(model, nu))
      error->all(FLERR,
                 "{}: Poisson's ratio nu = {} is outside the range of a stable {} solid "
                 "(-1 < nu < 1/2)",
                 cmd, arg[3], pdfrac::model_name(model));
    if (!(g0_one > 0.0))
      error->all(FLERR, "{}: fracture energy G0 must be > 0, got {}", cmd, arg[4]);
    youngs_one /= force->nktv2p;
    m = pdfrac::lps_moduli(model, youngs_one, nu);
  }
  if (!(delta_one > 0.0)) error->all(FLERR, "{}: horizon delta must be > 0, got {}", cmd, arg[5]);
  if (!raw) s0_one = pdfrac::lps_critical_stretch(fracture_rule, m, *influence, g0_one, delta_one);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "pd/lps: types {} {}: {} LPS, kappa = {:.8g}, G = {:.8g} (nu = {:.4g}), "
                   "s0 = {:.8g}, influence {}\n",
                   arg[0], arg[1], pdfrac::model_name(model), m.kappa, m.shear, nu, s0_one,
                   influence->name);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      moduli[(size_t) i * (atom->ntypes + 1) + j] = m;
      poisson[i][j] = nu;
      s00[i][j] = s0_one;
      delta[i][j] = delta_one;
      youngs[i][j] = youngs_one;
      g0[i][j] = g0_one;
      c_equivalent[i][j] = equivalent_micromodulus(m, g0_one, delta_one);
      alpha[i][j] = alpha_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Pair coeff pd/lps: no type pair in {} {}", arg[0], arg[1]);
}

// the micromodulus of the bond-based solid with the same P-wave modulus
// M = kappa + 2 G (d - 1) / d: its stable time step bounds the LPS one's (same waves),
// and the contact laws scale with it
double PairPDLPS::equivalent_micromodulus(const pdfrac::LpsModuli &m, double g0_in,
                                          double delta_in) const
{
  const int d = m.dimension;
  const double p_modulus = m.kappa + 2.0 * m.shear * (d - 1) / d;
  // the bond-based solid's M / E at its forced Poisson ratio: 3D and plane strain 6/5,
  // plane stress 9/8
  const double per_youngs = m.model == pdfrac::Model::PlaneStress ? 1.125 : 1.2;
  const pdfrac::Kernel *constant = pdfrac::find_kernel("constant");
  return pdfrac::bond_constants(m.model, *constant, p_modulus / per_youngs,
                                g0_in > 0.0 ? g0_in : 1.0, delta_in, thickness)
      .c0;
}

void PairPDLPS::mix(int i, int j)
{
  mix_horizon(i, j);
  if (!(youngs[i][i] > 0.0 && youngs[j][j] > 0.0))
    error->all(FLERR,
               "Pair style pd/lps: pair_coeff {} {} cannot be mixed from raw coefficients; "
               "give 'pair_coeff {} {} ...'",
               i, j, i, j);
  auto harmonic = [](double a, double b) { return 2.0 * a * b / (a + b); };
  youngs[i][j] = harmonic(youngs[i][i], youngs[j][j]);
  g0[i][j] = harmonic(g0[i][i], g0[j][j]);
  poisson[i][j] = 0.5 * (poisson[i][i] + poisson[j][j]);
  const pdfrac::LpsModuli m = pdfrac::lps_moduli(model, youngs[i][j], poisson[i][j]);
  moduli[(size_t) i * (atom->ntypes + 1) + j] = m;
  s00[i][j] = pdfrac::lps_critical_stretch(fracture_rule, m, *influence, g0[i][j], delta[i][j]);
  c_equivalent[i][j] = equivalent_micromodulus(m, g0[i][j], delta[i][j]);
  if (comm->me == 0)
    utils::logmesg(lmp, "pd/lps: types {} {} mixed: E = {:.8g}, nu = {:.4g}, s0 = {:.8g}\n", i, j,
                   youngs[i][j] * force->nktv2p, poisson[i][j], s00[i][j]);
}

double PairPDLPS::init_one(int i, int j)
{
  if (setflag[i][j] == 0) mix(i, j);
  alpha[j][i] = alpha[i][j];
  // peri/lps's short-range force constant 18 K / (pi delta^4) with the first node's K
  auto pmb_c = [&](int a, int b) {
    const double d2 = delta[a][b] * delta[a][b];
    return 18.0 * moduli_of(a, a).kappa / (MY_PI * d2 * d2);
  };
  contact_pmb_c0[i][j] = pmb_c(i, j);
  contact_pmb_c0[j][i] = pmb_c(j, i);
  contact_c0 = compat_lps ? contact_pmb_c0 : c_equivalent;
  moduli[(size_t) j * (atom->ntypes + 1) + i] = moduli_of(i, j);
  poisson[j][i] = poisson[i][j];
  s00[j][i] = s00[i][j];
  delta[j][i] = delta[i][j];
  c_equivalent[j][i] = c_equivalent[i][j];
  return pair_cutoff(i, j);
}

/* ----------------------------------------------------------------------
   PDBondModel: bonds with partial-volume weights (no kernel: omega shapes the state)
------------------------------------------------------------------------- */

bool PairPDLPS::make_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                          double &weight) const
{
  const double horizon = delta[itype][jtype];
  const double dx = 0.5 * (node_spacing(vi) + node_spacing(vj));
  if (!pdfrac::in_family(volume_rule, r0, horizon, dx)) return false;
  weight = volume_rule == pdfrac::VolumeRule::PAAC
               ? pdfrac::paac_fraction(xi[0], xi[1], dx, horizon)
               : pdfrac::volume_fraction(volume_rule, r0, horizon, dx);
  return weight > 1.0e-12;
}

double PairPDLPS::bond_stiffness(int itype, int jtype, int) const
{
  return c_equivalent[itype][jtype];
}

double PairPDLPS::bulk_stiffness(int itype) const
{
  const double d = delta[itype][itype];
  if (domain->dimension == 2)
    return 2.0 * MY_PI * thickness * c_equivalent[itype][itype] * d * d * d / 3.0;
  return MY_PI * c_equivalent[itype][itype] * d * d * d * d;
}

// the weighted volume's weight W = omega |xi|^2 w, and q(n) as the moment and the harmonic:
// beta = -sum W q / sum W q^2 (core/lps.h, lps_isotropy_coefficient)
PairPDLPS::AnisotropyTerms PairPDLPS::anisotropy_terms(int itype, int jtype, const double *d,
                                                       double r, double r0, double weight) const
{
  const double q =
      r > 0.0 ? pdfrac::lps_cubic_harmonic(domain->dimension, d[0] / r, d[1] / r, d[2] / r) : 0.0;
  const double omega = influence->value(r0, delta[itype][jtype]);
  return {omega * r0 * r0 * weight, q, q};
}

double PairPDLPS::family_sum_term(int itype, int jtype, double r0, double weight,
                                  double r0_stored) const
{
  // compat lps: peri/lps's m takes |xi| from the stored x0 without the periodic image, so
  // that a bond across a periodic boundary counts with the box length (init_model warns)
  const double r = compat_lps ? r0_stored : r0;
  return pdfrac::lps_weighted_volume_term(influence->value(r, delta[itype][jtype]), r, weight);
}

void PairPDLPS::add_stable_bound_inputs(std::vector<double> &in) const
{
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) in.push_back(c_equivalent[i][j]);
}

/* ---------------------------------------------------------------------- */

void PairPDLPS::write_restart_settings(FILE *fp)
{
  const auto names = pdfrac::influence_names();
  int influence_index = 0;
  for (size_t k = 0; k < names.size(); k++)
    if (names[k] == influence->name) influence_index = (int) k;
  const int flags[9] = {static_cast<int>(model),
                        static_cast<int>(volume_rule),
                        influence_index,
                        static_cast<int>(fracture_rule),
                        contact,
                        storage + (unstable_warn ? 32 : 0),
                        surface ? 1 : 0,
                        compat_lps ? 1 : 0,
                        isotropy_cubic ? 1 : 0};
  fwrite(flags, sizeof(int), 9, fp);
  fwrite(&thickness, sizeof(double), 1, fp);
  write_damage_law(fp);
  write_contact_restart(fp);
}

void PairPDLPS::read_restart_settings(FILE *fp)
{
  int flags[9];
  if (comm->me == 0) {
    utils::sfread(FLERR, flags, sizeof(int), 9, fp, nullptr, error);
    utils::sfread(FLERR, &thickness, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(flags, 9, MPI_INT, 0, world);
  MPI_Bcast(&thickness, 1, MPI_DOUBLE, 0, world);
  model = static_cast<pdfrac::Model>(flags[0]);
  model_set = true;
  volume_rule = static_cast<pdfrac::VolumeRule>(flags[1]);
  const auto names = pdfrac::influence_names();
  if (flags[2] < 0 || flags[2] >= (int) names.size())
    error->all(FLERR, "Pair style pd/lps: restart file names influence function {} of {} known",
               flags[2], names.size());
  influence = pdfrac::find_influence(names[flags[2]]);
  fracture_rule = static_cast<pdfrac::LpsFractureRule>(flags[3]);
  contact = flags[4];
  contact_set = true;
  storage = flags[5] % 32;
  unstable_warn = flags[5] >= 32;
  surface = flags[6] != 0;
  compat_lps = flags[7] != 0;
  isotropy_cubic = flags[8] != 0;
  read_damage_law(fp);
  read_contact_restart(fp);
}

void PairPDLPS::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      const pdfrac::LpsModuli &m = moduli_of(i, j);
      const double v[9] = {m.kappa,      m.shear,  poisson[i][j],      s00[i][j],  delta[i][j],
                           youngs[i][j], g0[i][j], c_equivalent[i][j], alpha[i][j]};
      fwrite(v, sizeof(double), 9, fp);
    }
}

void PairPDLPS::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (comm->me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      double v[9];
      if (comm->me == 0) utils::sfread(FLERR, v, sizeof(double), 9, fp, nullptr, error);
      MPI_Bcast(v, 9, MPI_DOUBLE, 0, world);
      pdfrac::LpsModuli m{model, pdfrac::model_dimension(model), v[0], v[1]};
      moduli[(size_t) i * (atom->ntypes + 1) + j] = m;
      poisson[i][j] = v[2];
      s00[i][j] = v[3];
      delta[i][j] = v[4];
      youngs[i][j] = v[5];
      g0[i][j] = v[6];
      c_equivalent[i][j] = v[7];
      alpha[i][j] = v[8];
    }
}

void *PairPDLPS::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "s0") == 0) return (void *) s00;
  if (strcmp(str, "c0") == 0) return (void *) c_equivalent;
  dim = 1;
  if (strcmp(str, "theta") == 0) return (void *) theta;
  return PairPD::extract(str, dim);
}

double PairPDLPS::memory_usage()
{
  return PairPD::memory_usage() + 3.0 * nmax_theta * sizeof(double) +
         (double) (bond_length.capacity() + neg_s0_next.capacity() + smin_next.capacity()) *
             sizeof(double) +
         (double) coefs.capacity() * sizeof(pdfrac::LpsBondCoef);
}
