/* Malformed PDFRAC input through LAMMPS: every pair_style pd/bond, pair_coeff,
   compute pd/damage/atom, fix pd/precrack and fix pd/nofail command that the styles
   reject must stop with an ERROR that names the offending keyword or value and says
   what was expected. One TEST per malformed command; each group also runs a correct
   control input, so that a broken (or silently accepting) style fails here too. The
   groups are split by style into test_errors_<style>.cpp; this header holds the input
   decks and helpers they share. */

#ifndef PDFRAC_TEST_ERRORS_INPUT_H
#define PDFRAC_TEST_ERRORS_INPUT_H

#include "lmp_fixture.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace pdtest_errors {

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;

// 4x4x4 simple cubic nodes of spacing 1 and volume 1, no pair style yet
const std::string k3D = R"(
units lj
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box 1 box
create_atoms 1 box
set group all volume 1.0
set group all density 1.0
)";

// 5x5 square grid of spacing 1, thickness 1 (volume 1), no pair style yet
const std::string k2D = R"(
units lj
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 1.0
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 box
set group all volume 1.0
set group all density 1.0
)";

// the same lattices with two atom types (left half type 1, right half type 2)
const std::string k3DTwoTypes = R"(
units lj
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box 2 box
create_atoms 1 box
region right block 1.5 INF INF INF INF INF
set region right type 2
set group all volume 1.0
set group all density 1.0
)";

const std::string kPair3D = "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\n";
const std::string kPair2D = "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\n";

// a LAMMPS instance per test
struct Lmp {
  LAMMPS *lmp;
  Lmp() : lmp(pdtest::open_lammps()) {}
  ~Lmp() { pdtest::close_lammps(lmp); }
  // commands that must run through
  void ok(const std::string &commands)
  {
    const std::string msg = error_of(lmp, commands);
    ASSERT_EQ(msg, "") << "unexpected ERROR in control input";
  }
  std::string err(const std::string &commands) { return error_of(lmp, commands); }
  double bonds() { return evaluate(lmp, "f_PD_FAMILY[1]"); }
  double broken() { return evaluate(lmp, "f_PD_FAMILY[2]"); }
};

inline bool has(const std::string &msg, const std::string &part)
{
  return msg.find(part) != std::string::npos;
}

// a data file with per-node volumes (peri: id type volume density x y z), written by
// rank 0, for volumes that `set` refuses
inline std::string write_peri_data(const std::string &tag, const double volumes[4])
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  long pid = (long) getpid();    // rank 0's, so that all ranks name the same file
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  const std::string path = "/tmp/pdfrac_test_errors_" + tag + "_" + std::to_string(pid) + ".data";
  if (rank == 0) {
    std::ofstream out(path);
    out << "PDFRAC test nodes\n\n4 atoms\n1 atom types\n\n"
        << "-1 5 xlo xhi\n-1 2 ylo yhi\n-1 2 zlo zhi\n\nAtoms # peri\n\n";
    for (int k = 0; k < 4; k++)
      out << k + 1 << " 1 " << volumes[k] << " 1.0 " << (double) k << " 0.0 0.0\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return path;
}

inline void remove_data(const std::string &path)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::remove(path.c_str());
}

const std::string kDataHead = R"(
units lj
dimension 3
boundary f f f
atom_style peri
atom_modify map array
)";

}    // namespace pdtest_errors

#endif
