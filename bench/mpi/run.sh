#!/bin/bash
# PDFRAC MPI benchmark: parallel efficiency of examples/crack-branching, 1 vs 2 MPI ranks.
# Usage: bench/mpi/run.sh [-r REPEAT] [-var NAME VALUE ...]... [--np N] [--keep]
#        e.g. bench/mpi/run.sh -var tend 5       (a short run for testing)
#        LMP=/path/to/lmp and MPIRUN=... override the binaries. See bench/mpi/README.md.
# Exit status: 0 = checks hold, 1 = a check failed, 2 = a LAMMPS run failed.
exec /usr/bin/python3 "$(dirname "$(readlink -f "$0")")/mpi_bench.py" "$@"
