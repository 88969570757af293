#!/bin/bash
# PDFRAC scene benchmark: peri/pmb vs pd/bond compat pmb on examples/peri-compare's
# projectile-cylinder scene, 1 MPI rank each.
# Usage: bench/scene/run.sh [-n STEPS] [-r REPEAT] [--track N] [--contact VALUE] [--keep]
#        (LMP=/path/to/lmp overrides the binary). See bench/scene/README.md.
# Exit status: 0 = checks hold, 1 = a check failed, 2 = a LAMMPS run failed.
exec /usr/bin/python3 "$(dirname "$(readlink -f "$0")")/scene_bench.py" "$@"
