/* ----------------------------------------------------------------------
   PDFRAC: pair_style pd/bond, restart files
------------------------------------------------------------------------- */

#include "pair_pd_bond.h"

#include "atom.h"
#include "comm.h"
#include "core/damage_law.h"
#include "error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using pdfrac::DamageRaisedCriticalStretch;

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
  // the damage law follows (files without it have beta and phi_c of the law raised here);
  // + 128: the rule for bonds across horizons follows; + 256: stencil yes
  const bool raised = damage_law == &pdfrac::damage_law<DamageRaisedCriticalStretch>();
  const double more[4] = {surface ? 1.0 : 0.0, raised ? damage_values[0] : 0.0,
                          raised ? damage_values[1] : 0.0,
                          (double) (storage + (any_lamina ? 16 : 0) + (unstable_warn ? 32 : 0) +
                                    64 + 128 + (use_stencil ? 256 : 0))};
  fwrite(more, sizeof(double), 4, fp);
  write_damage_law(fp);
  write_contact_restart(fp);
  write_graded_restart(fp);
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
  use_stencil = (packed / 256) % 2 == 1;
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
  if ((packed / 128) % 2 == 1) read_graded_restart(fp);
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
    const double v[8] = {l.on ? (l.fit_moments ? 2.0 : 1.0) : 0.0,
                         l.e11,
                         l.e22,
                         l.gm,
                         l.gf,
                         l.angle,
                         l.band,
                         kernel_index};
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
