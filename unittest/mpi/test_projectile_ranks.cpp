/* fix pd/projectile gives the same projectile on any number of ranks: an oblique 300 m/s
   impact that cracks a 3D glass plate, and a 1e5 m/s one whose contact is sub-stepped (40
   sub-steps a step), on 1 rank and on 2 ranks (the domain split through the impact point),
   have the same speed profile, contact counts and energy given to the target (f_p[17]) every
   step to round-off. Run through mpirun -np 2. */

#include "lmp_fixture.h"
#include "projectile_scene.h"

#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mpi.h>
#include <sstream>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {
const std::string kImpact =
    pdtest::projectile_plate(3.8) + "compute bonds all pd/bonds\ntimestep 2.0e-8\n";

struct Profile {
  // per step: vx vy vz speed ncontact fx fy fz, projection energy and dissipation
  std::vector<std::vector<double>> rows;
  double broken = 0.0;
};

const std::string kOblique = "0.0025 -0.0005 0.0003 0.00502 100.0 20.0 -300.0 density 7850 ";

Profile run_on(MPI_Comm comm, const std::string &name, const std::string &contact,
               const std::string &sphere = kOblique, const std::string &steps = "run 500")
{
  Profile p;
  LAMMPS *lmp = pdtest::open_lammps(comm);
  int rank;
  MPI_Comm_rank(comm, &rank);
  const std::string file = "pdfrac_test_projectile_ranks_" + name + ".txt";
  pdtest::run(lmp, std::string(kImpact) + "fix p all pd/projectile " + sphere + contact +
                       "\nfix rec all ave/time 1 1 1 f_p[4] f_p[5] f_p[6] f_p[11] f_p[10] f_p[7] "
                       "f_p[8] f_p[9] f_p[17] f_p[18] format \" %.17g\" file " +
                       file + "\n" + steps + "\nunfix rec\n");
  p.broken = pdtest::compute_vector(lmp, "bonds", 2);
  pdtest::close_lammps(lmp);
  if (rank != 0) return p;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    double value;
    ss >> value;    // step
    while (ss >> value) row.push_back(value);
    p.rows.push_back(row);
  }
  std::remove(file.c_str());
  return p;
}
}    // namespace

namespace {
void compare_ranks(const std::string &contact)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  Profile one, two;
  auto run_with = [&](MPI_Comm comm) {
    return run_on(comm, comm == MPI_COMM_WORLD ? "two" : "one", contact);
  };
  if (!pdtest::on_one_and_all_ranks(run_with, one, two)) return;

  ASSERT_EQ(one.rows.size(), 501u);
  ASSERT_EQ(two.rows.size(), one.rows.size());
  EXPECT_GT(two.broken, 100.0) << "the impact must crack the plate";
  const double v0 = std::sqrt(100.0 * 100.0 + 20.0 * 20.0 + 300.0 * 300.0);
  double worst_v = 0.0, worst_f = 0.0, max_f = 0.0, worst_e = 0.0;
  int contact_steps = 0;
  for (size_t s = 0; s < one.rows.size(); s++) {
    for (int k = 0; k < 4; k++)
      worst_v = std::max(worst_v, std::fabs(one.rows[s][k] - two.rows[s][k]));
    EXPECT_EQ(one.rows[s][4], two.rows[s][4]) << "nodes in contact differ at row " << s;
    contact_steps += one.rows[s][4] > 0.0;
    for (int k = 5; k < 8; k++) {
      worst_f = std::max(worst_f, std::fabs(one.rows[s][k] - two.rows[s][k]));
      max_f = std::max(max_f, std::fabs(one.rows[s][k]));
    }
    for (int k = 8; k < 10; k++)
      worst_e = std::max(worst_e, std::fabs(one.rows[s][k] - two.rows[s][k]));
  }
  const double slowdown = v0 - one.rows.back()[3];
  pdtest::report(
      contact +
      pdtest::format(", 1 vs 2 ranks: %.0f contact steps, speed %.6g -> %.6g m/s, "
                     "max speed difference %.3g m/s, ",
                     contact_steps, v0, one.rows.back()[3], worst_v) +
      pdtest::format("max force difference %.3g of %.3g N; broken bonds %.0f and %.0f; ", worst_f,
                     max_f, one.broken, two.broken) +
      pdtest::format("projection energy %.8g J, difference %.3g J", one.rows.back()[8], worst_e));
  EXPECT_GT(contact_steps, 100);
  EXPECT_GT(slowdown, 10.0) << "the projectile must slow down for the test to mean something";
  EXPECT_LT(worst_v, 1.0e-10 * v0);
  EXPECT_LT(worst_f, 1.0e-8 * max_f);
  EXPECT_LT(worst_e, 1.0e-10 * one.rows.back()[8]);
  EXPECT_EQ(one.broken, two.broken);
}
}    // namespace

TEST(ProjectileRanks, SpeedProfileOnOneAndTwoRanksAgrees)
{
  compare_ranks("contact project");
}

TEST(ProjectileRanks, PenaltyContactOnOneAndTwoRanksAgrees)
{
  compare_ranks("contact penalty 1.0e9 2.0e-4");
}

// 1e5 m/s at 7.33e-8 s: 2.9 radii a step, 59 contact sub-steps; the sphere passes the plate
// in two steps, so the comparison is of every sub-stepped contact
TEST(ProjectileRanks, SubSteppedHypervelocityOnOneAndTwoRanksAgrees)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run through mpirun -np 2";
  Profile one, two;
  auto run_with = [&](MPI_Comm comm) {
    return run_on(comm, comm == MPI_COMM_WORLD ? "fast_two" : "fast_one", "",
                  "0.0025 -0.0005 0.0003 0.00502 0 0 -1.0e5 density 7850 ",
                  // nodes pushed to 1e5 m/s move 7 mm a step: ghosts from far enough
                  "comm_modify cutoff 0.03\ntimestep 7.33e-8\nrun 4");
  };
  if (!pdtest::on_one_and_all_ranks(run_with, one, two)) return;
  ASSERT_EQ(one.rows.size(), 5u);
  ASSERT_EQ(two.rows.size(), one.rows.size());
  double worst_v = 0.0, worst_e = 0.0;
  int contact_steps = 0;
  for (size_t s = 0; s < one.rows.size(); s++) {
    for (int k = 0; k < 4; k++)
      worst_v = std::max(worst_v, std::fabs(one.rows[s][k] - two.rows[s][k]));
    EXPECT_EQ(one.rows[s][4], two.rows[s][4]) << "nodes in contact differ at row " << s;
    contact_steps += one.rows[s][4] > 0.0;
    worst_e = std::max(worst_e, std::fabs(one.rows[s][8] - two.rows[s][8]));
  }
  pdtest::report(pdtest::format("1e5 m/s, sub-stepped contact, 1 vs 2 ranks: speed 1e5 -> %.8g "
                                "m/s, max speed difference %.3g m/s; projection energy %.8g J, "
                                "difference %.3g J",
                                one.rows.back()[3], worst_v, one.rows.back()[8], worst_e));
  EXPECT_GT(contact_steps, 0);
  EXPECT_LT(one.rows.back()[3], 0.99e5);
  EXPECT_LT(worst_v, 1.0e-10 * 1.0e5);
  EXPECT_LT(worst_e, 1.0e-10 * one.rows.back()[8]);
}
