#!/bin/sh
# Run the J-integral inputs (serial, from this folder); every output goes to out/:
# out/log.sent, out/log.dent (and out/sent.dump, out/dent.dump with -var dump 1).
#   ./run.sh                                  in.sent and in.dent, defaults
#   ./run.sh sent -var delta 0.0015 -var dump 1   one input; extra arguments go to lmp
# Environment: LMP (LAMMPS binary, default: the lmp that tools/find-lmp prints),
#              OUT (output folder, relative to this folder, default out).
set -e
cd "$(dirname "$0")"
LMP=${LMP:-$(../../tools/find-lmp)}
OUT=${OUT:-out}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
names=""
while [ $# -gt 0 ]; do
  case "$1" in
    sent|dent) names="$names $1"; shift ;;
    *) break ;;
  esac
done
mkdir -p "$OUT"
for name in ${names:-sent dent}; do
  "$LMP" -in "in.$name" -log "$OUT/log.$name" -screen none -var outdir "$OUT" "$@"
  grep "^J-integral" "$OUT/log.$name"
done
