#!/bin/bash
# PDFRAC bench/stencil/deck.sh: the seed-resolution impact deck (examples/impact/in.impact-graded,
# 1.08 M nodes, 196 M bonds) for a few microseconds at 100 m/s with pair_style pd/bond
# stencil no and stencil yes, on NP ranks: seconds per step of each and their ratio. The two
# runs must end with the same broken bonds and projectile speed (exit status 2 if not).
# Usage: bench/stencil/deck.sh [-np N] [-t MICROSECONDS]   (LMP=path of lmp, default the
#        build of tools/test.sh). About 4 minutes on 2 cores; needs about 3.2 GB of memory.
set -u
HERE="$(dirname "$(readlink -f "$0")")"
TOP="$(dirname "$(dirname "$HERE")")"
NP=2
T=4
while [ $# -gt 0 ]; do
  case "$1" in
    -np) NP="$2"; shift 2 ;;
    -t) T="$2"; shift 2 ;;
    *) echo "deck.sh: unknown option '$1' (expected -np N or -t MICROSECONDS)" >&2; exit 1 ;;
  esac
done
LMP="${LMP:-$TOP/build/lammps-2026/lmp}"
[ -x "$LMP" ] || { echo "deck.sh: no lmp at $LMP (set LMP=...)" >&2; exit 1; }
export LD_LIBRARY_PATH="$(dirname "$LMP"):${LD_LIBRARY_PATH:-}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
OUT="$TOP/bench/out/stencil"
mkdir -p "$OUT"
LOG="$OUT/deck-$(date +%Y%m%d-%H%M%S).txt"
{
  echo "PDFRAC stencil on the impact deck $(date +%Y-%m-%d), $NP ranks, ${T} us at 100 m/s"
  echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name:[[:space:]]*//p')"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$LOG"
cd "$TOP/examples/impact" || exit 1
declare -A per_step result
for s in no yes; do
  mpirun -np "$NP" "$LMP" -in in.impact-graded -var v0 100 -var tmax "$T" -var dumps 0 \
    -var stencil "$s" -var outdir "$OUT" -var label "deck-$s" -log "$OUT/log.deck-$s" \
    > "$OUT/out.deck-$s" 2>&1 || { echo "stencil $s: the run failed (see $OUT/out.deck-$s)" | tee -a "$LOG"; exit 1; }
  loop=$(grep -E "^Loop time of [0-9.]+ on .* for [1-9][0-9]* steps" "$OUT/log.deck-$s" | tail -1)
  secs=$(echo "$loop" | awk '{print $4}')
  steps=$(echo "$loop" | awk '{print $9}')
  per_step[$s]=$(awk -v a="$secs" -v n="$steps" 'BEGIN{printf "%.4f", a / n}')
  result[$s]=$(grep "^RESULT" "$OUT/log.deck-$s" | sed 's/^RESULT deck-[a-z]*: //')
  grep "stencil takes" "$OUT/log.deck-$s" | head -1 | tee -a "$LOG"
  echo "stencil $s: $steps steps in $secs s: ${per_step[$s]} s per step" | tee -a "$LOG"
done
echo "stencil no / yes: $(awk -v a="${per_step[no]}" -v b="${per_step[yes]}" 'BEGIN{printf "%.2f", a / b}')x per step" | tee -a "$LOG"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$LOG"
if [ "${result[no]}" != "${result[yes]}" ]; then
  printf 'the runs disagree:\n  no:  %s\n  yes: %s\n' "${result[no]}" "${result[yes]}" | tee -a "$LOG"
  exit 2
fi
echo "same result: ${result[yes]}" | tee -a "$LOG"
echo "log: $LOG"
