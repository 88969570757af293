/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond
   Bond-based peridynamics (Silling 2000; Silling & Askari 2005) with the Bobaru-group
   discretisation (Hu 2012; Hu, Ha & Bobaru 2010): one loop over bonds stored once.
   This file: construction, pair coefficients, initialisation, the stable time step, the
   energies and extract; the keywords in pair_pd_bond_settings.cpp, the bond loop in
   pair_pd_bond_loop.cpp, contact in pair_pd_bond_contact.cpp, restart files in
   pair_pd_bond_restart.cpp, lamina types in pair_pd_bond_lamina.cpp.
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

// a raw critical stretch above this is warned about
static constexpr double kLargeCriticalStretch = 0.1;

/* ---------------------------------------------------------------------- */

PairPDBond::PairPDBond(LAMMPS *lmp) :
    PairPD(lmp, "pd/bond"), kernel(pdfrac::find_kernel("constant")), compat_pmb(false),
    use_stencil(false), c0(nullptr), s00(nullptr), alpha(nullptr), cfiber(nullptr),
    s0fiber(nullptr), any_lamina(false), lamina_logged(false), s0_new(nullptr), nmax(0),
    coef_version(-1), graded_table(false), pmb_tracking(false), all_alpha_zero(false),
    s0_track_next(true), uniform_s00(false), s0_from_bonds(false), threshold_is_s00(false),
    uniform_pmb_alpha(false), track_min_stretch(false), pmb_per_bond(false), pmb_s00_min(0.0),
    pmb_alpha_max(0.0), kernel_logged(false), stencil_built(false), stencil_stale(true),
    stencil_log_pending(false), stencil_off_said(false), stencil_partner_version(-1),
    stencil_geometry_version(-1), stencil_coef_version(-1), stencil_nlocal(-1), stencil_nall(-1)
{
  if (lmp->citeme) lmp->citeme->add(cite_pdfrac);
  build_settings_names =
      "model, kernel, volume rule, thickness, surface, storage, horizons and patch";
}

PairPDBond::~PairPDBond()
{
  if (copymode) return;
  if (allocated) {
    memory->destroy(c0);
    memory->destroy(s00);
    memory->destroy(alpha);
    memory->destroy(cfiber);
    memory->destroy(s0fiber);
  }
  memory->destroy(s0_new);
}

/* ---------------------------------------------------------------------- */

void PairPDBond::allocate()
{
  allocate_common();
  const int n = atom->ntypes;
  memory->create(c0, n + 1, n + 1, "pair:c0");
  memory->create(s00, n + 1, n + 1, "pair:s00");
  memory->create(alpha, n + 1, n + 1, "pair:alpha");
  contact_c0 = c0;
  memory->create(cfiber, n + 1, n + 1, "pair:cfiber");
  memory->create(s0fiber, n + 1, n + 1, "pair:s0fiber");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) cfiber[i][j] = s0fiber[i][j] = 0.0;
  lamina.assign(n + 1,
                Lamina{false, false, 0, 0, 0, 0, 0, 0.5, nullptr, pdfrac::LaminaConstants{}});
  pair_kernel.assign((n + 1) * (n + 1), nullptr);
  any_lamina = false;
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

  const PairCoeff p =
      strcmp(arg[2], "raw") == 0 ? parse_raw_coeff(narg, arg) : parse_engineering_coeff(narg, arg);
  if (!(p.delta > 0.0))
    error->all(FLERR, "Pair coeff pd/bond: horizon delta must be > 0, got {}", p.delta);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      c0[i][j] = p.c0;
      s00[i][j] = p.s0;
      alpha[i][j] = p.alpha;
      delta[i][j] = p.delta;
      youngs[i][j] = p.youngs;
      g0[i][j] = p.g0;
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

// pair_coeff I J raw c delta s0 [alpha]: peri/pmb's numbers
PairPDBond::PairCoeff PairPDBond::parse_raw_coeff(int narg, char **arg)
{
  PairCoeff p;
  if (narg != 6 && narg != 7)
    error->all(FLERR,
               "Pair coeff pd/bond raw: expected 'I J raw c delta s0 [alpha]', got {} "
               "arguments",
               narg);
  const std::string cmd = "Pair coeff pd/bond raw";
  p.c0 = pdfrac::finite_numeric(FLERR, arg[3], lmp, cmd, "c");
  p.delta = pdfrac::finite_numeric(FLERR, arg[4], lmp, cmd, "horizon delta");
  p.s0 = pdfrac::finite_numeric(FLERR, arg[5], lmp, cmd, "s0");
  if (narg == 7) p.alpha = pdfrac::finite_numeric(FLERR, arg[6], lmp, cmd, "alpha");
  if (!(p.c0 > 0.0)) error->all(FLERR, "Pair coeff pd/bond raw: c must be > 0, got {}", arg[3]);
  if (!(p.s0 > 0.0)) error->all(FLERR, "Pair coeff pd/bond raw: s0 must be > 0, got {}", arg[5]);
  if (p.alpha != 0.0 && !compat_pmb)
    error->all(FLERR, "Pair coeff pd/bond raw: alpha = {} needs pair_style pd/bond compat pmb",
               arg[6]);
  // linear bonds far beyond the strains of brittle solids (1e-4 to 1e-2)
  if (p.s0 > kLargeCriticalStretch && comm->me == 0)
    error->warning(FLERR,
                   "Pair coeff pd/bond raw: critical stretch s0 = {} is above {}: a bond "
                   "would stay linear up to {:.3g} times its length (brittle solids have s0 "
                   "of 1e-4 to 1e-2; is s0 in the right position, 'I J raw c delta s0'?)",
                   arg[5], kLargeCriticalStretch, 1.0 + p.s0);
  return p;
}

// pair_coeff I J E G0 delta: c0 and s0 of the model and kernel
PairPDBond::PairCoeff PairPDBond::parse_engineering_coeff(int narg, char **arg)
{
  PairCoeff p;
  if (narg != 5)
    error->all(FLERR, "Pair coeff pd/bond: expected 'I J E G0 delta', got {} arguments", narg);
  const std::string cmd = "Pair coeff pd/bond";
  const double youngs_in = pdfrac::finite_numeric(FLERR, arg[2], lmp, cmd, "Young's modulus E");
  const double g0_in = pdfrac::finite_numeric(FLERR, arg[3], lmp, cmd, "fracture energy G0");
  p.delta = pdfrac::finite_numeric(FLERR, arg[4], lmp, cmd, "horizon delta");
  // E in pressure units: c0 in force/volume^2 needs it in energy/volume
  const double youngs = youngs_in / force->nktv2p;
  if (!(youngs_in > 0.0))
    error->all(FLERR, "Pair coeff pd/bond: Young's modulus E must be > 0, got {}", arg[2]);
  if (!(g0_in > 0.0))
    error->all(FLERR, "Pair coeff pd/bond: fracture energy G0 must be > 0, got {}", arg[3]);
  if (!(p.delta > 0.0))
    error->all(FLERR, "Pair coeff pd/bond: horizon delta must be > 0, got {}", arg[4]);
  p.youngs = youngs;
  p.g0 = g0_in;
  const auto bc = pdfrac::bond_constants(model, *kernel, youngs, g0_in, p.delta, thickness);
  p.c0 = bc.c0;
  p.s0 = bc.s0;
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "pd/bond: types {} {}: {} {} kernel, c0 = {:.8g}, s0 = {:.8g} "
                   "(forced Poisson ratio {:.4g})\n",
                   arg[0], arg[1], pdfrac::model_name(model), kernel->name, p.c0, p.s0,
                   pdfrac::forced_poisson_ratio(model));
  return p;
}

/* ----------------------------------------------------------------------
   init_style's checks of pd/bond (PairPD::init_style runs them)
------------------------------------------------------------------------- */

void PairPDBond::init_model()
{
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
  return pair_cutoff(i, j);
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

/* ----------------------------------------------------------------------
   graded node sets: the bonds of the rule (one, or two directed halves for dual), each
   with the partial volume and kernel shape of its own horizon h and the micromodulus of h
   relative to the type pair's c0 (core/horizon_rule.h); the loop gives it the critical
   stretch of h
------------------------------------------------------------------------- */

bool PairPDBond::make_graded_bond(int itype, int jtype, const double *xi, double r0, double vi,
                                  double vj, double hi, double hj, double &weight) const
{
  const double dx = 0.5 * (node_spacing(vi) + node_spacing(vj));
  pdfrac::HorizonBond bonds[2];
  const int n = pdfrac::horizon_bonds(
      horizon_rule, hi, hj, r0, [&](double h) { return pdfrac::family_cutoff(volume_rule, h, dx); },
      bonds);
  const pdfrac::Kernel &k = kernel_of(itype, jtype);
  weight = 0.0;
  bool any = false;
  for (int b = 0; b < n; b++) {
    const double h = bonds[b].horizon;
    if (!pdfrac::in_family(volume_rule, r0, h, dx)) continue;
    const double w = pair_weight(k, xi, r0, h, dx);
    if (!(w > 1.0e-12)) continue;
    weight +=
        bonds[b].share * w * pdfrac::micromodulus_ratio(domain->dimension, delta[itype][jtype], h);
    any = true;
  }
  return any;
}

std::string PairPDBond::graded_unsupported() const
{
  if (compat_pmb) return "compat pmb reproduces peri/pmb, whose horizon is one per type pair";
  if (any_lamina)
    return "the fiber bonds of lamina types are scaled for one resolution (use one horizon)";
  return "";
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
  mix_horizon(i, j);
  auto harmonic = [](double a, double b) { return 2.0 * a * b / (a + b); };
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

/* ----------------------------------------------------------------------
   at every setup: the stable time step of the families, logged, and a warning when the
   time step exceeds it
------------------------------------------------------------------------- */

void PairPDBond::setup()
{
  check_fiber_bonds_have_a_lamina();
  // (a run's setup may have changed the rows: pre-cracks, no-fail marks)
  stencil_stale = true;
  stencil_log_pending = use_stencil;
  stencil_off_said = false;
  // equal node volumes go into the bond coefficients
  find_uniform_volume();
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
  setup_stable_step();
  log_lamina_scaling();
  if (comm->me == 0 && !kernel_logged) {
    utils::logmesg(lmp, "pd/bond: bond kernel compiled for {} on this machine\n",
                   pdfrac::chunk_kernel_isa());
    kernel_logged = true;
  }
  check_timestep();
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

// what pd/bond's stable bound is computed from besides the nodes: the micromoduli
void PairPDBond::add_stable_bound_inputs(std::vector<double> &in) const
{
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      in.push_back(c0[i][j]);
      in.push_back(cfiber[i][j]);
    }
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
    return 0.25 * pdfrac::bond_coefficient(*this, *family, type, i, j, b) * s * s * r0;
  });
  double sum = 0.0;
  for (int i = 0; i < nlocal; i++) sum += half[i] * atom->vfrac[i];
  return sum;
}

void *PairPDBond::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "c0") == 0) return (void *) c0;
  if (strcmp(str, "s0") == 0) return (void *) s00;
  if (strcmp(str, "c0_fiber") == 0) return (void *) cfiber;
  if (strcmp(str, "s0_fiber") == 0) return (void *) s0fiber;
  // the bulk scaling factors of the lamina bonds, per scaling class (class t - 1: type t
  // with its pair_coeff angle), found when the families were built
  dim = 1;
  if (strcmp(str, "lamina_scale_matrix") == 0 && !bulk_scale[0].empty())
    return (void *) bulk_scale[0].data();
  if (strcmp(str, "lamina_scale_fiber") == 0 && !bulk_scale[1].empty())
    return (void *) bulk_scale[1].data();
  return PairPD::extract(str, dim);
}

double PairPDBond::memory_usage()
{
  double bytes = PairPD::memory_usage() + (double) nmax * sizeof(double);
  bytes += (double) coefs.capacity() * sizeof(BondCoef);
  for (const auto &s : stencils) bytes += s.bytes();
  bytes +=
      (double) stencil_xref.capacity() * sizeof(double) + (double) stencil_candidate.capacity();
  return bytes;
}
