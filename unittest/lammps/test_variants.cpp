/* pair_style pd/bond's variants from one table: every damage law x kernel x contact law
   runs the same collision of two pre-cracked 2D glass plates (bonds break, contact acts),
   and for each the storage (geometry table / per-bond) and the threads (pd/bond/omp, 2)
   must not change the run: the same broken bonds, positions to round-off. Each run must
   conserve momentum (Newton's third law per bond and per contact pair) and the energy
   ledger must close. */

#include "lmp_fixture.h"

#include "force.h"
#include "lammps.h"
#include "pair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::run;

namespace {

struct Variant {
  const char *name;
  const char *law, *kernel, *contact;
};

// every law x kernel x contact
std::vector<Variant> variants()
{
  static const char *laws[][2] = {{"critical", ""},
                                  {"raised", " damage raised 2.0 0.3"},
                                  {"weibull", " damage weibull k 6 scale 1.0 seed 7"}};
  static const char *kernels[][2] = {{"constant", " kernel constant"}, {"conical", " kernel conical"}};
  static const char *contacts[][2] = {
      {"nocontact", " contact none"}, {"pmb", " contact pmb"}, {"hertz", " contact hertz 3.8e10"}};
  static std::vector<std::string> names;
  std::vector<Variant> out;
  names.reserve(18);
  for (auto &l : laws)
    for (auto &k : kernels)
      for (auto &c : contacts) {
        names.push_back(std::string(l[0]) + "_" + k[0] + "_" + c[0]);
        out.push_back({names.back().c_str(), l[1], k[1], c[1]});
      }
  return out;
}

// two 2D glass plates of 14 x 10 nodes (1 mm), each with a short pre-crack, 1 mm apart,
// striking each other at 2 x 40 m/s for 200 steps of 1e-7 s (they meet after about 125;
// longer, the fragments' collisions amplify the threads' round-off differences)
std::string collision(const Variant &v, const std::string &storage)
{
  return std::string("units si\ndimension 2\nboundary s s p\natom_style peri\n"
                     "atom_modify map array\nlattice sq 0.001 origin 0.5 0.5 0\n"
                     "region box block -1 30 -1 11 -0.5 0.5\ncreate_box 1 box\n"
                     "region left block 0 14 0 10 -0.5 0.5\nregion right block 15 29 0 10 -0.5 0.5\n"
                     "create_atoms 1 region left\ncreate_atoms 1 region right\n"
                     "group left region left\ngroup right region right\n"
                     "set group all volume 1.0e-6\nset group all density 2440\n"
                     "pair_style pd/bond") +
      v.law + v.kernel + v.contact + storage +
      "\npair_coeff * * 72.0e9 3.8 0.003\n"
      "fix crack all pd/precrack segment 0.007 0.0 0.007 0.004 segment 0.022 0.006 0.022 0.010\n"
      "velocity left set 40 0 0 units box\nvelocity right set -40 0 0 units box\n"
      "fix nve all nve\ntimestep 1.0e-7\nneighbor 0.0005 bin\n"
      "compute led all pd/energy/ledger\ncompute bonds all pd/bonds\n"
      "thermo_style custom step pe ke c_led[13] c_bonds[2]\nrun 200 post no\n";
}

class Variants : public ::testing::TestWithParam<Variant> {};

std::string variant_name(const ::testing::TestParamInfo<Variant> &info)
{
  return info.param.name;
}

}    // namespace

TEST_P(Variants, StorageAndThreadsChangeNothingAndMomentumAndEnergyAreKept)
{
  const Variant v = GetParam();
  LAMMPS *table = pdtest::open_lammps();
  LAMMPS *bond = pdtest::open_lammps();
  LAMMPS *threads = pdtest::open_lammps();
  run(threads, "package omp 2\nsuffix omp");
  run(table, collision(v, " storage table"));
  run(bond, collision(v, " storage bond"));
  run(threads, collision(v, " storage table"));
  ASSERT_EQ(std::string(threads->force->pair_style), "pd/bond/omp");

  const double broken = evaluate(table, "c_bonds[2]");
  EXPECT_GT(broken, 0.0) << "the collision must break bonds";
  EXPECT_LT(evaluate(table, "vcm(left,x)"), 39.0) << "the plates must meet";
  EXPECT_EQ(evaluate(bond, "c_bonds[2]"), broken);
  EXPECT_EQ(evaluate(threads, "c_bonds[2]"), broken);
  const auto x = pdtest::positions(table);
  EXPECT_LT(pdtest::max_difference(x, pdtest::positions(bond)), 1e-13);
  EXPECT_LT(pdtest::max_difference(x, pdtest::positions(threads)), 1e-11);
  // momentum: the plates' total is zero at the start
  const double p = std::fabs(evaluate(table, "vcm(all,x)")) + std::fabs(evaluate(table, "vcm(all,y)"));
  EXPECT_LT(p, 1e-9 * 40.0);
  // the ledger's relative residual (element 13)
  const double residual = std::fabs(evaluate(table, "c_led[13]"));
  pdtest::report(std::string("variant ") + v.name +
                 format(": %g bonds broken, ledger residual %.3g", broken, residual));
  // peri/pmb's contact law is stiffer than the bonds and not in the stable step: its energy
  // error is larger (doc/compute_pd_energy_ledger.rst)
  const bool pmb_contact = std::string(v.contact) == " contact pmb";
  EXPECT_LT(residual, pmb_contact ? 5e-2 : 1e-3);
  pdtest::close_lammps(table);
  pdtest::close_lammps(bond);
  pdtest::close_lammps(threads);
}

INSTANTIATE_TEST_SUITE_P(LawKernelContact, Variants, ::testing::ValuesIn(variants()), variant_name);
