/* ----------------------------------------------------------------------
   PDFRAC: command pd/graded. The nodes of a graded set (core/graded_lattice.h) become
   atoms of atom_style peri: each rank creates the nodes whose centres lie in its
   sub-domain, with atom IDs from the set's global order, so that the IDs do not depend on
   the number of ranks. Per-node spacing, horizon and level live in a fix property/atom
   (custom per-atom vectors): they migrate with the atoms, go into restart files, and dump
   custom, compute property/atom and set read them by name.
------------------------------------------------------------------------- */

#include "pd_graded.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "modify.h"
#include "region.h"
#include "pdfrac_compat.h"
#include "pdfrac_parse.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

using namespace LAMMPS_NS;

namespace {
const char *const kCmd = "pd/graded";
const char kAxis[3] = {'x', 'y', 'z'};
// the custom per-atom vectors: name, 1 = double (d_), 0 = integer (i_)
const char *const kNames[3] = {"pd_dx", "pd_delta", "pd_level"};
const int kIsDouble[3] = {1, 1, 0};
const char *const kSyntax =
    "pd/graded type dx0 m M density rho [zone level xlo xhi ylo yhi "
    "(zlo zhi)] ... [region ID | body xlo xhi ylo yhi (zlo zhi)] [thickness h]";
}    // namespace

void PDGraded::command(int narg, char **arg)
{
  check_setup();
  Settings s;
  parse(narg, arg, s);
  check_body(s);
  // the core's checks (body a whole number of cells, zones inside and nested)
  std::unique_ptr<pdfrac::GradedLattice> lattice;
  try {
    lattice.reset(new pdfrac::GradedLattice(domain->dimension, s.body, s.dx0, s.zones));
  } catch (std::invalid_argument &e) {
    error->all(FLERR, "{}: {}", kCmd, e.what());
  }
  if (comm->me == 0) {
    for (const auto &note : lattice->notes()) error->warning(FLERR, "{}: {}", kCmd, note);
    // a zone of level k - 1 at least one of its horizons wider than each zone of level k
    // keeps every change of spacing to a factor 2 (doc/graded_bonds.rst: a factor 4 needs
    // the widest bond factors of the patch-test correction and reflects the most)
    for (const auto &note : lattice->sharp_transitions((int) std::ceil(s.m)))
      error->warning(FLERR,
                     "{}: {}; let the zone of the level below reach one of its horizons beyond it",
                     kCmd, note);
  }
  const bigint created = create_nodes(*lattice, s);
  finish(*lattice, s, created);
}

void PDGraded::check_setup()
{
  if (!domain->box_exist)
    error->all(FLERR, "{}: the simulation box must exist first (create_box or read_data)", kCmd);
  if (!atom->peri_flag) error->all(FLERR, "{} requires atom_style peri", kCmd);
  if (!atom->tag_enable)
    error->all(FLERR, "{}: the nodes need atom IDs (atom_modify id yes)", kCmd);
  if (domain->triclinic)
    error->all(FLERR, "{}: the body is an axis-aligned box; a triclinic box is not supported",
               kCmd);
  if (atom->nextra_store)
    error->all(FLERR,
               "{}: the per-atom data of fixes read from a restart file are not restored yet; "
               "define those fixes before {}",
               kCmd, kCmd);
  if (domain->dimension == 2 && !(domain->boxlo[2] <= 0.0 && 0.0 < domain->boxhi[2]))
    error->all(FLERR, "{}: a 2D box must contain z = 0 (the nodes' plane), got z from {} to {}",
               kCmd, domain->boxlo[2], domain->boxhi[2]);
}

void PDGraded::parse(int narg, char **arg, Settings &s)
{
  if (narg < 2) error->all(FLERR, "{}: expected at least a type and dx0: {}", kCmd, kSyntax);
  if (!utils::is_integer(arg[0]) || utils::inumeric(FLERR, arg[0], false, lmp) < 1 ||
      utils::inumeric(FLERR, arg[0], false, lmp) > atom->ntypes)
    error->all(FLERR, "{}: atom type must be a whole number from 1 to {}, got {}", kCmd,
               atom->ntypes, arg[0]);
  s.type = utils::inumeric(FLERR, arg[0], false, lmp);
  s.dx0 = number(arg[1], "dx0");
  if (!(s.dx0 > 0.0)) error->all(FLERR, "{}: dx0 must be > 0, got {}", kCmd, arg[1]);
  int iarg = 2;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "zone") {
      iarg = parse_zone(narg, arg, iarg, s);
      continue;
    }
    if (key == "body") {
      iarg = parse_body(narg, arg, iarg, s);
      continue;
    }
    if (key == "region") {
      if (iarg + 2 > narg) error->all(FLERR, "{}: keyword region needs a region ID", kCmd);
      body_of_region(arg[iarg + 1], s);
      iarg += 2;
      continue;
    }
    if (utils::is_double(key))
      error->all(FLERR,
                 "{}: unexpected number {} after the bounds (in {}D a zone takes a level and {} "
                 "bounds, body {} bounds)",
                 kCmd, key, domain->dimension, 2 * domain->dimension, 2 * domain->dimension);
    if (key != "m" && key != "density" && key != "thickness")
      error->all(FLERR,
                 "{}: unknown keyword '{}' (expected m, density, zone, region, body or thickness)",
                 kCmd, key);
    if (iarg + 2 > narg) error->all(FLERR, "{}: keyword {} needs a value", kCmd, key);
    const double v = number(arg[iarg + 1], key);
    if (!(v > 0.0)) error->all(FLERR, "{}: {} must be > 0, got {}", kCmd, key, arg[iarg + 1]);
    if (key == "m") s.m = v, s.m_set = true;
    if (key == "density") s.rho = v, s.rho_set = true;
    if (key == "thickness") s.thickness = v, s.thickness_set = true;
    iarg += 2;
  }
  if (!s.m_set) error->all(FLERR, "{}: keyword m (horizon / spacing) is required", kCmd);
  if (!s.rho_set) error->all(FLERR, "{}: keyword density is required", kCmd);
  if (s.thickness_set && domain->dimension == 3)
    error->all(FLERR, "{}: thickness is for 2D only (dimension 3)", kCmd);
}

// a finite number, or an ERROR naming the argument
double PDGraded::number(const char *arg, const std::string &what)
{
  if (!utils::is_double(arg))
    error->all(FLERR, "{}: {} must be a number, got '{}'", kCmd, what, arg);
  return pdfrac::finite_numeric(FLERR, arg, lmp, kCmd, what);
}

// a bound in box units; INF or EDGE is the body's own bound
double PDGraded::bound(const char *arg, const std::string &what, bool lower)
{
  if (strcmp(arg, "INF") == 0 || strcmp(arg, "EDGE") == 0)
    return lower ? -std::numeric_limits<double>::infinity()
                 : std::numeric_limits<double>::infinity();
  return number(arg, what);
}

int PDGraded::parse_zone(int narg, char **arg, int iarg, Settings &s)
{
  const int dim = domain->dimension;
  const int n = (int) s.zones.size() + 1;
  if (iarg + 2 + 2 * dim > narg)
    error->all(FLERR,
               "{}: zone {} needs a level and {} bounds (zone level xlo xhi ylo yhi{}), "
               "got {} values",
               kCmd, n, 2 * dim, dim == 3 ? " zlo zhi" : "", narg - iarg - 1);
  pdfrac::GradedZone z;
  const char *level = arg[iarg + 1];
  if (!utils::is_integer(level) || utils::inumeric(FLERR, level, false, lmp) < 1 ||
      utils::inumeric(FLERR, level, false, lmp) > pdfrac::GradedLattice::kMaxLevel)
    error->all(FLERR, "{}: zone {}: level must be a whole number from 1 to {}, got {}", kCmd, n,
               pdfrac::GradedLattice::kMaxLevel, level);
  z.level = utils::inumeric(FLERR, level, false, lmp);
  for (int a = 0; a < dim; a++) {
    z.box.lo[a] = bound(arg[iarg + 2 + 2 * a], fmt::format("zone {} {}lo", n, kAxis[a]), true);
    z.box.hi[a] = bound(arg[iarg + 3 + 2 * a], fmt::format("zone {} {}hi", n, kAxis[a]), false);
  }
  s.zones.push_back(z);
  return iarg + 2 + 2 * dim;
}

int PDGraded::parse_body(int narg, char **arg, int iarg, Settings &s)
{
  const int dim = domain->dimension;
  if (iarg + 1 + 2 * dim > narg)
    error->all(FLERR, "{}: body needs {} bounds (body xlo xhi ylo yhi{}), got {} values", kCmd,
               2 * dim, dim == 3 ? " zlo zhi" : "", narg - iarg - 1);
  for (int a = 0; a < dim; a++) {
    s.body.lo[a] = number(arg[iarg + 1 + 2 * a], fmt::format("body {}lo", kAxis[a]));
    s.body.hi[a] = number(arg[iarg + 2 + 2 * a], fmt::format("body {}hi", kAxis[a]));
  }
  s.body_set = true;
  return iarg + 1 + 2 * dim;
}

// the body as the bounds of a block region
void PDGraded::body_of_region(const char *id, Settings &s)
{
  Region *region = pdfrac::compat::region_by_id(domain, id);
  if (!region) error->all(FLERR, "{}: region {} does not exist", kCmd, id);
  if (strcmp(region->style, "block") != 0 || !region->interior || !region->bboxflag)
    error->all(FLERR, "{}: region {} must be a block with side in (the body is a box), got {}",
               kCmd, id, region->style);
  const double lo[3] = {region->extent_xlo, region->extent_ylo, region->extent_zlo};
  const double hi[3] = {region->extent_xhi, region->extent_yhi, region->extent_zhi};
  for (int a = 0; a < domain->dimension; a++) {
    s.body.lo[a] = lo[a];
    s.body.hi[a] = hi[a];
  }
  s.body_set = true;
}

// the body (the box by default) must lie in the box; INF bounds of zones become its bounds
void PDGraded::check_body(Settings &s)
{
  const int dim = domain->dimension;
  for (int a = 0; a < dim; a++) {
    // LAMMPS grows a shrink-wrapped box by a margin: not the body
    if (!s.body_set && (domain->boundary[a][0] >= 2 || domain->boundary[a][1] >= 2))
      error->all(FLERR,
                 "{}: the box is shrink-wrapped along {}, which makes it larger than the body; "
                 "give the body with region ID (e.g. the region of create_box) or body",
                 kCmd, kAxis[a]);
    if (!s.body_set) {
      s.body.lo[a] = domain->boxlo[a];
      s.body.hi[a] = domain->boxhi[a];
    }
    const double tol = 1.0e-12 * domain->prd[a];
    if (s.body.lo[a] < domain->boxlo[a] - tol || s.body.hi[a] > domain->boxhi[a] + tol)
      error->all(FLERR, "{}: the body must lie in the box: {} from {} to {}, the box from {} to {}",
                 kCmd, kAxis[a], s.body.lo[a], s.body.hi[a], domain->boxlo[a], domain->boxhi[a]);
    for (auto &z : s.zones) {
      if (std::isinf(z.box.lo[a])) z.box.lo[a] = s.body.lo[a];
      if (std::isinf(z.box.hi[a])) z.box.hi[a] = s.body.hi[a];
    }
  }
}

// the fix property/atom of the per-node values: made by the first pd/graded, or defined by
// the user after read_restart (then its values are the restart file's)
void PDGraded::find_storage(int index[3])
{
  Fix *fix = pdfrac::compat::fix_by_id(modify, storage_id());
  if (!fix)
    modify->add_fix(fmt::format("{} all property/atom d_{} d_{} i_{} ghost yes", storage_id(),
                                kNames[0], kNames[1], kNames[2]));
  else if (strcmp(fix->style, "property/atom") != 0)
    error->all(FLERR, "{}: fix ID {} is taken by a fix of style {}; {} stores its values there",
               kCmd, storage_id(), fix->style, kCmd);
  for (int k = 0; k < 3; k++) {
    int flag = -1, cols = -1;
    index[k] = atom->find_custom(kNames[k], flag, cols);
    if (index[k] < 0 || flag != kIsDouble[k] || cols != 0)
      error->all(FLERR,
                 "{}: fix {} does not hold the per-atom vector {}_{}; define it as 'fix {} all "
                 "property/atom d_{} d_{} i_{} ghost yes'",
                 kCmd, storage_id(), kIsDouble[k] ? "d" : "i", kNames[k], storage_id(), kNames[0],
                 kNames[1], kNames[2]);
  }
}

// this rank's nodes: centres in [sublo, subhi), IDs after the largest existing one
bigint PDGraded::create_nodes(const pdfrac::GradedLattice &lattice, const Settings &s)
{
  int index[3];
  find_storage(index);
  tagint maxtag_mine = 0, maxtag = 0;
  for (int i = 0; i < atom->nlocal; i++) maxtag_mine = MAX(maxtag_mine, atom->tag[i]);
  MPI_Allreduce(&maxtag_mine, &maxtag, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  if ((double) maxtag + (double) lattice.count() > (double) MAXTAGINT)
    error->all(FLERR, "{}: {} nodes after atom ID {} exceed the largest atom ID {}", kCmd,
               lattice.count(), maxtag, (bigint) MAXTAGINT);
  const bool two_d = domain->dimension == 2;
  const double volume_factor = two_d ? s.thickness : 1.0;
  const int nlocal_before = atom->nlocal;
  lattice.visit(domain->sublo, domain->subhi, [&](const pdfrac::GradedNode &node) {
    double x[3] = {node.x[0], node.x[1], two_d ? 0.0 : node.x[2]};
    atom->avec->create_atom(s.type, x);
    // (create_atom may have grown the per-atom arrays)
    const int i = atom->nlocal - 1;
    atom->tag[i] = maxtag + 1 + (tagint) node.index;
    atom->vfrac[i] = node.volume * volume_factor;
    atom->rmass[i] = s.rho;    // atom_style peri: the mass of a node is its density
    atom->dvector[index[0]][i] = node.dx;
    atom->dvector[index[1]][i] = s.m * node.dx;
    atom->ivector[index[2]][i] = node.level;
  });
  // what other fixes, computes and variables keep per atom, for the new atoms
  atom->data_fix_compute_variable(nlocal_before, atom->nlocal);
  bigint mine = atom->nlocal - nlocal_before, created = 0;
  MPI_Allreduce(&mine, &created, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return created;
}

void PDGraded::finish(const pdfrac::GradedLattice &lattice, const Settings &s, bigint created)
{
  if (created != lattice.count())
    error->all(FLERR,
               "{}: the ranks created {} nodes of the {} of the set (a sub-domain misses "
               "part of the body)",
               kCmd, created, lattice.count());
  atom->natoms += created;
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  if (comm->me != 0) return;
  std::string levels;
  for (int k = 0; k <= lattice.max_level(); k++)
    levels += fmt::format("\n  level {}: {} nodes, spacing {:.8g}, horizon {:.8g}", k,
                          lattice.count_at_level(k), lattice.spacing(k), s.m * lattice.spacing(k));
  utils::logmesg(lmp, "{}: created {} nodes of type {} in a {}D body of volume {:.10g}{}\n", kCmd,
                 created, s.type, domain->dimension,
                 lattice.body_volume() * (domain->dimension == 2 ? s.thickness : 1.0), levels);
}
