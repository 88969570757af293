/* PDFRAC test helpers: a LAMMPS instance driven through the C++ API, silent,
   with errors turned into exceptions that tests can inspect. */
#ifndef PDFRAC_TEST_LMP_FIXTURE_H
#define PDFRAC_TEST_LMP_FIXTURE_H

#include <map>
#include <mpi.h>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace pdtest {

constexpr double kPi = 3.14159265358979323846;

// printf-style formatting of up to six numbers, for building LAMMPS commands
std::string format(const char *fmt, double a = 0, double b = 0, double c = 0, double d = 0,
                   double e = 0, double f = 0);

// a measured value printed on rank 0 as "[ measured ] ...", so a test run documents it
void report(const std::string &line);

// the HHB partial-volume fraction (Hu, Ha & Bobaru 2010), written out independently of
// the package's partial_volume.h, for the tests' own lattice sums
inline double hhb_fraction(double r, double delta, double dx)
{
  if (r <= delta - 0.5 * dx) return 1.0;
  if (r <= delta + 0.5 * dx) return (delta + 0.5 * dx - r) / dx;
  return 0.0;
}

// a LAMMPS instance on comm (MPI_COMM_WORLD by default), no log, no screen
LAMMPS_NS::LAMMPS *open_lammps(MPI_Comm comm = MPI_COMM_WORLD);
void close_lammps(LAMMPS_NS::LAMMPS *lmp);
// the same, with LAMMPS's log written to logfile (warnings included), for tests that read it
LAMMPS_NS::LAMMPS *open_lammps_logged(const std::string &logfile);

// a communicator holding rank 0 of MPI_COMM_WORLD alone (MPI_COMM_NULL on the other
// ranks), to run the 1-rank reference of a 1-vs-2-rank comparison
MPI_Comm rank0_alone();

// run_on(comm) on rank 0 alone and then on all ranks of MPI_COMM_WORLD; true on rank 0,
// where one and two hold the two results
template <class Result, class RunOn>
bool on_one_and_all_ranks(RunOn run_on, Result &one, Result &all)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm solo = rank0_alone();
  if (rank == 0) {
    one = run_on(solo);
    MPI_Comm_free(&solo);
  }
  all = run_on(MPI_COMM_WORLD);
  return rank == 0;
}

// run commands (one per line); an ERROR propagates as an exception
void run(LAMMPS_NS::LAMMPS *lmp, const std::string &commands);

// the ERROR message of the commands, or "" if they ran through
std::string error_of(LAMMPS_NS::LAMMPS *lmp, const std::string &commands);

// a global value: a thermo keyword or a variable expression, e.g. "pe" or "v_x"
double evaluate(LAMMPS_NS::LAMMPS *lmp, const std::string &expression);

// element (1-based) of a compute's global vector, computed now (valid between runs)
double compute_vector(LAMMPS_NS::LAMMPS *lmp, const std::string &id, int index);

// per-atom data of the local atoms keyed by atom ID (gathered on every rank)
std::map<long, std::vector<double>> forces(LAMMPS_NS::LAMMPS *lmp);
std::map<long, std::vector<double>> positions(LAMMPS_NS::LAMMPS *lmp);
// reference positions (atom_style peri x0)
std::map<long, std::vector<double>> reference_positions(LAMMPS_NS::LAMMPS *lmp);
std::map<long, std::vector<double>> velocities(LAMMPS_NS::LAMMPS *lmp);
std::map<long, double> per_atom_compute(LAMMPS_NS::LAMMPS *lmp, const std::string &id);

// max over atoms and components of |a - b|, absolute, and relative to max |a|
double max_difference(const std::map<long, std::vector<double>> &a,
                      const std::map<long, std::vector<double>> &b);
double max_relative_difference(const std::map<long, std::vector<double>> &a,
                               const std::map<long, std::vector<double>> &b);

}    // namespace pdtest

#endif
