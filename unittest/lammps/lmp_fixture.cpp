#include "lmp_fixture.h"

#include "atom.h"
#include "compute.h"
#include "exceptions.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

using LAMMPS_NS::LAMMPS;

namespace pdtest {

LAMMPS *open_lammps(MPI_Comm comm)
{
  // PDTEST_SCREEN=1 shows LAMMPS's output, for debugging a test
  const bool screen = getenv("PDTEST_SCREEN") != nullptr;
  const char *args[] = {"pdtest",
                        "-log",
                        "none",
                        "-echo",
                        screen ? "screen" : "none",
                        "-screen",
                        screen ? "stdout" : "none",
                        "-nocite"};
  int argc = sizeof(args) / sizeof(args[0]);
  if (screen) argc -= 1;
  return new LAMMPS(argc, (char **) args, comm);
}

std::string format(const char *fmt, double a, double b, double c, double d, double e, double f)
{
  char buf[1024];
  snprintf(buf, sizeof(buf), fmt, a, b, c, d, e, f);
  return buf;
}

void report(const std::string &line)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) std::printf("[ measured ] %s\n", line.c_str());
}

MPI_Comm rank0_alone()
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm solo;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &solo);
  return solo;
}

LAMMPS *open_lammps_logged(const std::string &logfile)
{
  const char *args[] = {"pdtest", "-log",    logfile.c_str(), "-echo",
                        "none",   "-screen", "none",          "-nocite"};
  int argc = sizeof(args) / sizeof(args[0]);
  return new LAMMPS(argc, (char **) args, MPI_COMM_WORLD);
}

void close_lammps(LAMMPS *lmp)
{
  delete lmp;
}

void run(LAMMPS *lmp, const std::string &commands)
{
  std::istringstream in(commands);
  std::string line;
  while (std::getline(in, line)) lmp->input->one(line);
}

std::string error_of(LAMMPS *lmp, const std::string &commands)
{
  try {
    run(lmp, commands);
  } catch (LAMMPS_NS::LAMMPSException &e) {
    return e.what();
  }
  return "";
}

double evaluate(LAMMPS *lmp, const std::string &expression)
{
  return lmp->input->variable->compute_equal(expression);
}

namespace {
  // gather (tag, n values) from all ranks
  std::map<long, std::vector<double>> gather(LAMMPS *lmp, int n,
                                             const std::vector<double> &mine_vals,
                                             const std::vector<long> &mine_tags)
  {
    MPI_Comm world = lmp->world;
    int nprocs;
    MPI_Comm_size(world, &nprocs);
    int count = (int) mine_tags.size();
    std::vector<int> counts(nprocs), displs(nprocs), vcounts(nprocs), vdispls(nprocs);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    int total = 0;
    for (int p = 0; p < nprocs; p++) {
      displs[p] = total;
      vcounts[p] = counts[p] * n;
      vdispls[p] = total * n;
      total += counts[p];
    }
    std::vector<long> tags(total);
    std::vector<double> vals((size_t) total * n);
    MPI_Allgatherv(mine_tags.data(), count, MPI_LONG, tags.data(), counts.data(), displs.data(),
                   MPI_LONG, world);
    MPI_Allgatherv(mine_vals.data(), count * n, MPI_DOUBLE, vals.data(), vcounts.data(),
                   vdispls.data(), MPI_DOUBLE, world);
    std::map<long, std::vector<double>> out;
    for (int k = 0; k < total; k++)
      out[tags[k]] =
          std::vector<double>(vals.begin() + (size_t) k * n, vals.begin() + (size_t) (k + 1) * n);
    return out;
  }

  std::map<long, std::vector<double>> per_atom3(LAMMPS *lmp, double **a)
  {
    std::vector<double> vals;
    std::vector<long> tags;
    for (int i = 0; i < lmp->atom->nlocal; i++) {
      tags.push_back((long) lmp->atom->tag[i]);
      for (int d = 0; d < 3; d++) vals.push_back(a[i][d]);
    }
    return gather(lmp, 3, vals, tags);
  }
}    // namespace

std::map<long, std::vector<double>> forces(LAMMPS *lmp)
{
  return per_atom3(lmp, lmp->atom->f);
}

std::map<long, std::vector<double>> positions(LAMMPS *lmp)
{
  return per_atom3(lmp, lmp->atom->x);
}

double compute_vector(LAMMPS *lmp, const std::string &id, int index)
{
  int icompute = lmp->modify->find_compute(id);
  if (icompute < 0) throw std::runtime_error("no compute " + id);
  auto c = lmp->modify->compute[icompute];
  c->compute_vector();
  return c->vector[index - 1];
}

std::map<long, std::vector<double>> reference_positions(LAMMPS *lmp)
{
  return per_atom3(lmp, lmp->atom->x0);
}

std::map<long, std::vector<double>> velocities(LAMMPS *lmp)
{
  return per_atom3(lmp, lmp->atom->v);
}

std::map<long, double> per_atom_compute(LAMMPS *lmp, const std::string &id)
{
  int icompute = lmp->modify->find_compute(id);
  if (icompute < 0) throw std::runtime_error("no compute " + id);
  auto c = lmp->modify->compute[icompute];
  c->compute_peratom();
  std::vector<double> vals;
  std::vector<long> tags;
  for (int i = 0; i < lmp->atom->nlocal; i++) {
    tags.push_back((long) lmp->atom->tag[i]);
    vals.push_back(c->vector_atom[i]);
  }
  std::map<long, double> out;
  for (const auto &kv : gather(lmp, 1, vals, tags)) out[kv.first] = kv.second[0];
  return out;
}

double max_difference(const std::map<long, std::vector<double>> &a,
                      const std::map<long, std::vector<double>> &b)
{
  double diff = 0.0;
  for (const auto &kv : a) {
    const auto &other = b.at(kv.first);
    for (size_t d = 0; d < kv.second.size(); d++)
      diff = std::max(diff, std::fabs(kv.second[d] - other[d]));
  }
  return diff;
}

double max_relative_difference(const std::map<long, std::vector<double>> &a,
                               const std::map<long, std::vector<double>> &b)
{
  double scale = 0.0;
  for (const auto &kv : a)
    for (double v : kv.second) scale = std::max(scale, std::fabs(v));
  return max_difference(a, b) / scale;
}

}    // namespace pdtest

// every LAMMPS test executable: MPI around GoogleTest
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // only rank 0 reports, so a 2-rank run prints one result
  if (rank != 0 && !getenv("PDTEST_ALL_RANKS")) {
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int status = RUN_ALL_TESTS();
  int worst = status;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
