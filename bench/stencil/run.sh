#!/bin/bash
# PDFRAC bench/stencil: build bench/stencil/stencil_loop.cpp with the package's flags and with
# -march=native, run both on one rank's share of the impact deck's fine zone (or the sizes
# given), print the tables. See bench/stencil/README.md.
# Usage: bench/stencil/run.sh [stencil_loop options, e.g. --nx 64 --ny 32 --nz 24 -r 3]
#        (CXX=g++). Binaries and the log go to bench/out/stencil/ (git-ignored).
# Exit status non-zero if a build fails or a stencil loop disagrees with the package's loop.
set -u
HERE="$(dirname "$(readlink -f "$0")")"
BENCH="$(dirname "$HERE")"
SRC="$(dirname "$BENCH")/src"
CXX="${CXX:-g++}"
OUT="$BENCH/out/stencil"
mkdir -p "$OUT"
LOG="$OUT/stencil-$(date +%Y%m%d-%H%M%S).txt"
status=0
{
  echo "PDFRAC stencil loop $(date +%Y-%m-%d)"
  echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name:[[:space:]]*//p'), $($CXX --version | head -1)"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$LOG"
for build in package native; do
  flags="-O3 -fno-math-errno"
  [ "$build" = native ] && flags="$flags -march=native"
  bin="$OUT/stencil_loop-$build"
  if ! $CXX $flags -std=c++11 -I "$SRC" -o "$bin" "$HERE/stencil_loop.cpp" \
      "$SRC/core/bond_kernel.cpp" "$SRC/core/damage_law.cpp"; then
    echo "build $build ($flags) failed" | tee -a "$LOG"
    status=1
    continue
  fi
  echo | tee -a "$LOG"
  echo "== build: $flags" | tee -a "$LOG"
  "$bin" "$@" 2>&1 | tee -a "$LOG"
  [ "${PIPESTATUS[0]}" -eq 0 ] || status=1
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$LOG"
echo "log: $LOG"
exit $status
