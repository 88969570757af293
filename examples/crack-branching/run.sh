#!/bin/sh
# Run the crack-branching example on 2 MPI ranks from this folder. Every output goes to out/:
# out/log.crack-branching, out/tips.crack-branching, out/damage.final.crack-branching and
# out/images/damage-<t>us.png.
#   ./run.sh                      full run (m = 4, 43 us)
#   ./run.sh -var tend 10         extra arguments go to lmp
#   INPUT=in.ha-bobaru ./run.sh   another input (out/log.ha-bobaru, out/tips.ha-bobaru, ...);
#                                 in.crack-branching-lps: pair_style pd/lps (out/log.crack-branching-lps, ...)
#   OUT=. ./run.sh                into this folder: overwrites the committed tips.* and
#                                 images/*.png (for maintainers regenerating them)
# Environment: LMP (LAMMPS binary, default: the lmp that tools/find-lmp prints), NP (ranks,
#              default 2), MPIRUN (default mpirun), INPUT (default in.crack-branching),
#              OUT (output folder, relative to this folder, default out).
set -e
cd "$(dirname "$0")"
LMP=${LMP:-$(../../tools/find-lmp)}
NP=${NP:-2}
MPIRUN=${MPIRUN:-mpirun}
INPUT=${INPUT:-in.crack-branching}
OUT=${OUT:-out}
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
mkdir -p "$OUT"
exec "$MPIRUN" -np "$NP" "$LMP" -in "$INPUT" -log "$OUT/log.${INPUT#in.}" -var outdir "$OUT" "$@"
