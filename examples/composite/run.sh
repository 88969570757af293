#!/bin/sh
# The short runs of the composite example (serial, from this folder), each writing into out/:
# out/log.<name>, out/extent.<name>, out/damage.final.<name> and the damage maps
# out/images/<name>-{all,fiber}-<t>us.png. The list is the seed's (Hu 2012 ch. 4) where it
# was affordable on a shared 2-core machine; see README.md. Each run is made with both
# lamina scalings: NAME with the default 'scaling moments', NAME-seed with 'scaling seed'
# (band 0.25).
#   ./run.sh            all runs below, both scalings
#   ./run.sh NAME ...   only those runs (NAME: both scalings; NAME-seed: the seed's only)
#   ./run.sh NAME -var tend 5 ...   one run with extra lmp arguments (a short check)
# Environment: LMP (LAMMPS binary, default: the lmp that tools/find-lmp prints),
#              OUT (output folder, relative to this folder, default out),
#              SCALINGS (default "moments seed"; e.g. SCALINGS=moments for the default only).
set -e
cd "$(dirname "$0")"
LMP=${LMP:-$(../../tools/find-lmp)}
OUT=${OUT:-out}
mkdir -p "$OUT"
SCALINGS=${SCALINGS:-moments seed}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
run() {
  base=$1; shift
  for scaling in $SCALINGS; do
    if [ "$scaling" = moments ]; then name=$base; else name=$base-$scaling; fi
    if [ -n "$ONLY" ] && ! echo " $ONLY " | grep -q -e " $base " -e " $name "; then continue; fi
    echo "== $name: $* -var scaling $scaling${EXTRA:+; with $EXTRA}"
    start=$(date +%s%N)
    "$LMP" -in in.composite -log "$OUT/log.$name" -screen none -var outdir "$OUT" -var out $name \
      -var scaling $scaling $EXTRA "$@"
    grep -E "^(composite:|FINAL)" "$OUT/log.$name"
    tenths=$(( ($(date +%s%N) - start) / 100000000 ))
    echo "   wall $((tenths / 10)).$((tenths % 10)) s"
  done
}
ONLY=""
EXTRA=""
while [ $# -gt 0 ]; do
  case "$1" in
    -var) EXTRA="$*"; break ;;
    *) ONLY="$ONLY $1"; shift ;;
  esac
done
# phi = 0: fibers across the notch (Case A: along the load)
run phi0-A-30MPa   -var phi 0  -var case A -var sigma 30e6
run phi0-B-30MPa   -var phi 0  -var case B -var sigma 30e6
# phi = 90: fibers along the notch, load across them
run phi90-A-2MPa   -var phi 90 -var case A -var sigma 2e6
run phi90-A-4MPa   -var phi 90 -var case A -var sigma 4e6
run phi90-B-8MPa   -var phi 90 -var case B -var sigma 8e6
run phi90-B-12MPa  -var phi 90 -var case B -var sigma 12e6
# phi = 45
run phi45-A-8MPa   -var phi 45 -var case A -var sigma 8e6 -var tend 100 -var frames 25 50 75 100
run phi45-B-20MPa  -var phi 45 -var case B -var sigma 20e6
run phi45-B-33MPa  -var phi 45 -var case B -var sigma 33e6
# phi = 25 (off the grid lines), m = 5, 7
run phi25-A-m5     -var phi 25 -var case A -var sigma 8e6 -var m 5
run phi25-A-m7     -var phi 25 -var case A -var sigma 8e6 -var m 7
run phi25-A-d4m5   -var phi 25 -var case A -var sigma 8e6 -var m 5 -var delta 4e-3
run phi25-A-d3m5   -var phi 25 -var case A -var sigma 8e6 -var m 5 -var delta 3e-3
# phi = 45, case A to 500 us
run phi45-A-500us  -var phi 45 -var case A -var sigma 8e6 -var tend 500 -var frames 100 250 500
# phi = 0, case A at 30 MPa, 50 us: m-convergence (delta = 4 mm: m = 3, 6, 12; delta = 2 mm:
# m = 3, 4, 8) and delta-convergence (m = 5: delta = 4, 3, 2, 1 mm)
for dm in 4:3 4:6 4:12 2:3 2:4 2:8 4:5 3:5 2:5 1:5; do
  d=${dm%%:*}; mm=${dm##*:}
  run phi0-A-d${d}m${mm} -var phi 0 -var sigma 30e6 -var delta ${d}e-3 -var m ${mm} -var tend 50 -var frames 25 50
done
