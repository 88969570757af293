/* ----------------------------------------------------------------------
   PDFRAC: compute pd/cracktip
   The cracked nodes (damage >= threshold) of all ranks are gathered on every rank, which
   then find the same tips (src/core/crack_tips.h), whatever the number of ranks.
------------------------------------------------------------------------- */

#include "compute_pd_cracktip.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_pd_family.h"
#include "group.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pd_bond_model.h"
#include "pdfrac_compat.h"
#include "pdfrac_mpi.h"
#include "pdfrac_parse.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {
constexpr int kValues = 10;
}

ComputePDCrackTip::ComputePDCrackTip(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), threshold(0.35), spacing_set(false), gap_set(false), branch_set(false),
    maxtips(8), family(nullptr), nmax(0), damage(nullptr), intact(nullptr), values(nullptr),
    tips(nullptr), last_step(-1), last_time(0.0), max_speed(0.0), branch_time(0.0), window(0.0)
{
  if (domain->dimension != 2)
    error->all(FLERR, "Compute pd/cracktip: tracks cracks of 2D bodies (dimension 2 only)");
  bool seed_set = false;
  int iarg = 3;
  auto value = [&](const char *key) {
    if (iarg + 1 >= narg) error->all(FLERR, "Compute pd/cracktip: keyword '{}' needs a value", key);
    return pdfrac::finite_numeric(FLERR, arg[iarg + 1], lmp, "Compute pd/cracktip", key);
  };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "seed") {
      if (iarg + 2 >= narg)
        error->all(FLERR, "Compute pd/cracktip: keyword 'seed' needs 2 values: x y");
      options.seed_x =
          pdfrac::finite_numeric(FLERR, arg[iarg + 1], lmp, "Compute pd/cracktip", "seed x");
      options.seed_y =
          pdfrac::finite_numeric(FLERR, arg[iarg + 2], lmp, "Compute pd/cracktip", "seed y");
      seed_set = true;
      iarg += 3;
      continue;
    }
    if (key == "threshold") {
      threshold = value("threshold");
      if (!(threshold > 0.0 && threshold <= 1.0))
        error->all(FLERR, "Compute pd/cracktip: threshold must be in (0,1], got {}", arg[iarg + 1]);
    } else if (key == "direction") {
      if (iarg + 1 >= narg)
        error->all(FLERR, "Compute pd/cracktip: keyword 'direction' needs a value");
      const std::string d = arg[iarg + 1];
      if (d == "x" || d == "+x")
        options.axis = 0, options.sign = 1;
      else if (d == "-x")
        options.axis = 0, options.sign = -1;
      else if (d == "y" || d == "+y")
        options.axis = 1, options.sign = 1;
      else if (d == "-y")
        options.axis = 1, options.sign = -1;
      else
        error->all(FLERR, "Compute pd/cracktip: unknown direction '{}', expected x, -x, y or -y",
                   d);
    } else if (key == "spacing") {
      options.spacing = value("spacing");
      if (!(options.spacing > 0.0))
        error->all(FLERR, "Compute pd/cracktip: spacing must be > 0, got {}", arg[iarg + 1]);
      spacing_set = true;
    } else if (key == "gap") {
      options.gap = value("gap");
      if (!(options.gap > 0.0))
        error->all(FLERR, "Compute pd/cracktip: gap must be > 0, got {}", arg[iarg + 1]);
      gap_set = true;
    } else if (key == "branch") {
      options.min_branch = value("branch");
      if (!(options.min_branch >= 0.0))
        error->all(FLERR, "Compute pd/cracktip: branch must be >= 0, got {}", arg[iarg + 1]);
      branch_set = true;
    } else if (key == "window") {
      window = value("window");
      if (!(window >= 0.0))
        error->all(FLERR, "Compute pd/cracktip: window must be >= 0, got {}", arg[iarg + 1]);
    } else if (key == "maxtips") {
      if (iarg + 1 >= narg)
        error->all(FLERR, "Compute pd/cracktip: keyword 'maxtips' needs a value");
      maxtips = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxtips < 1)
        error->all(FLERR, "Compute pd/cracktip: maxtips must be >= 1, got {}", arg[iarg + 1]);
    } else
      error->all(FLERR,
                 "Compute pd/cracktip: unknown keyword '{}', expected seed, threshold, direction, "
                 "spacing, gap, branch, window or maxtips",
                 key);
    iarg += 2;
  }
  if (!seed_set)
    error->all(FLERR,
               "Compute pd/cracktip: keyword 'seed x y' (where the crack starts) is required");

  vector_flag = 1;
  size_vector = kValues;
  extvector = 0;
  array_flag = 1;
  size_array_rows = maxtips;
  size_array_cols = 3;
  extarray = 0;
  memory->create(values, kValues, "pd/cracktip:values");
  memory->create(tips, maxtips, 3, "pd/cracktip:tips");
  vector = values;
  array = tips;
}

ComputePDCrackTip::~ComputePDCrackTip()
{
  memory->destroy(values);
  memory->destroy(tips);
  memory->destroy(damage);
  memory->destroy(intact);
}

void ComputePDCrackTip::init()
{
  family = FixPDFamily::find(modify);
  auto model = dynamic_cast<pdfrac::PDBondModel *>(force->pair);
  if (!family || !model)
    error->all(FLERR, "Compute pd/cracktip requires pair_style pd/bond defined before the run");
  if (!spacing_set) {
    // the largest node spacing of the group
    double vmax = 0.0, all = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) vmax = MAX(vmax, atom->vfrac[i]);
    MPI_Allreduce(&vmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    if (!(all > 0.0))
      error->all(FLERR, "Compute pd/cracktip: group {} has no nodes", group->names[igroup]);
    options.spacing = model->node_spacing(all);
  }
  if (!gap_set) options.gap = 2.0 * options.spacing;
  if (!branch_set) options.min_branch = 2.0 * options.gap;
}

/* ----------------------------------------------------------------------
   tips of this step; speeds from the tips of the previous invocation (nearest previous
   tip to each tip), the branching time of the first invocation that saw two branches
------------------------------------------------------------------------- */

void ComputePDCrackTip::find_tips()
{
  if (last_step == update->ntimestep) return;
  if (atom->nmax > nmax) {
    memory->destroy(damage);
    memory->destroy(intact);
    nmax = atom->nmax;
    memory->create(damage, nmax, "pd/cracktip:damage");
    memory->create(intact, nmax, "pd/cracktip:intact");
    since.reset();
  }
  family->node_damage(damage, intact, -1, &since);

  // every rank gathers the cracked nodes of all ranks
  std::vector<double> mine;
  const int *mask = atom->mask;
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && damage[i] >= threshold) mine.insert(mine.end(), {x[i][0], x[i][1]});
  const std::vector<double> all = pdfrac::gather_on_all(world, mine);
  std::vector<pdfrac::Point2> cracked;
  for (size_t k = 0; k + 1 < all.size(); k += 2) cracked.push_back({all[k], all[k + 1]});

  const auto res = pdfrac::find_crack_tips(cracked, options);
  const double now = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  const double dt = now - last_time;

  // a tip's speed: how far it moved since the previous invocation, from the previous tip
  // nearest to it
  std::vector<double> speed(res.tips.size(), 0.0);
  if (last_step >= 0 && dt > 0.0 && !last_tips.empty())
    for (size_t k = 0; k < res.tips.size(); k++) {
      double best = -1.0;
      for (const auto &t : last_tips) {
        const double d = std::hypot(res.tips[k].x - t.x, res.tips[k].y - t.y);
        if (best < 0.0 || d < best) best = d;
      }
      speed[k] = best / dt;
    }
  // the leading tip's speed: how far it moved over the last `window` (at least the time
  // since the previous invocation), from the tip of then nearest to it (the same branch: the
  // leading tip may change from one branch to the other). Distances, not path lengths: the
  // path through the runs zigzags across a spacing.
  double lead_speed = res.leading >= 0 ? speed[res.leading] : 0.0;
  if (res.leading >= 0 && !recent.empty()) {
    size_t k = recent.size() - 1;
    while (k > 0 && now - recent[k].first < window) k--;
    const auto &then = recent[k];
    const auto &tip = res.tips[res.leading];
    double best = -1.0;
    for (const auto &t : then.second) {
      const double d = std::hypot(tip.x - t.x, tip.y - t.y);
      if (best < 0.0 || d < best) best = d;
    }
    if (now > then.first && best >= 0.0) lead_speed = best / (now - then.first);
    // what no later window needs
    if (k > 0) recent.erase(recent.begin(), recent.begin() + k);
  }
  recent.push_back({now, res.tips});
  max_speed = MAX(max_speed, lead_speed);
  if (res.branched && branch_time == 0.0) branch_time = now;

  values[0] = (double) res.tips.size();
  values[1] = res.length;
  values[2] = res.leading >= 0 ? res.tips[res.leading].x : options.seed_x;
  values[3] = res.leading >= 0 ? res.tips[res.leading].y : options.seed_y;
  values[4] = lead_speed;
  values[5] = max_speed;
  values[6] = branch_time;
  values[7] = res.branched ? res.branch_x : 0.0;
  values[8] = res.branched ? res.branch_y : 0.0;
  values[9] = res.branched ? res.branch_angle : 0.0;
  for (int k = 0; k < maxtips; k++)
    for (int c = 0; c < 3; c++) tips[k][c] = 0.0;
  for (int k = 0; k < (int) res.tips.size() && k < maxtips; k++) {
    tips[k][0] = res.tips[k].x;
    tips[k][1] = res.tips[k].y;
    tips[k][2] = speed[k];
  }

  last_tips = res.tips;
  last_time = now;
  last_step = update->ntimestep;
}

void ComputePDCrackTip::compute_vector()
{
  invoked_vector = update->ntimestep;
  find_tips();
}

void ComputePDCrackTip::compute_array()
{
  invoked_array = update->ntimestep;
  find_tips();
}

double ComputePDCrackTip::memory_usage()
{
  return 2.0 * nmax * sizeof(double) + (double) maxtips * 3 * sizeof(double);
}
