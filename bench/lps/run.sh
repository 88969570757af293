#!/bin/bash
# PDFRAC LPS benchmark: LAMMPS's peri/lps vs pd/lps compat lps on a 16^3 sc block, 1 MPI rank.
# Usage: bench/lps/run.sh [-n STEPS] [-r REPEAT] [--boundary p|s|p,s] [--plain] [--threads N]
#        [--tol TOL] [--keep]   (LMP=/path/to/lmp overrides the binary). See bench/README.md.
# Exit status: 0 = checks hold, 1 = a check failed, 2 = a LAMMPS run failed.
exec /usr/bin/python3 "$(dirname "$(readlink -f "$0")")/lps_bench.py" "$@"
