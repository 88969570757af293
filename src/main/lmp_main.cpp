/* ----------------------------------------------------------------------
   PDFRAC: the main() of this build's lmp executable.

   The build turns LAMMPS's exceptions on (the tests catch ERRORs). LAMMPS's own main then
   ends an error of one rank (Error::one, e.g. an input file that cannot be opened, or atoms
   out of range) with MPI_Abort, without flushing the screen and the log file: when the
   output goes to a file or a pipe, as in batch jobs, the ERROR line and everything before it
   are lost, from log.lammps too. This main flushes every stream before it aborts; otherwise
   it runs LAMMPS as LAMMPS's own does.
------------------------------------------------------------------------- */

#include "exceptions.h"
#include "input.h"
#include "lammps.h"

#include <cstdio>
#include <exception>
#include <mpi.h>

using LAMMPS_NS::LAMMPS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  try {
    auto *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    lmp->input->file();
    delete lmp;
  } catch (LAMMPS_NS::LAMMPSAbortException &) {
    // one rank's error: the others cannot be told, so the job ends
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  } catch (LAMMPS_NS::LAMMPSException &) {
    // an error of all ranks: they end together
    std::fflush(nullptr);
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    return 1;
  } catch (std::exception &e) {
    std::fprintf(stderr, "ERROR: %s\n", e.what());
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
