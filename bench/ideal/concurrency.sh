#!/bin/bash
# How well do the two cores of this machine run two compute-bound jobs at once?
# Runs the standalone ideal bond loop (bench/ideal, split-def-fmv and ideal-def) alone,
# then two copies at the same time, and prints the aggregate speed-up (2 = perfect).
# This bounds what threads or MPI ranks can gain on a small, cache-resident problem.
# Usage: bench/ideal/concurrency.sh [STEPS]   (builds bench/out/ideal/ideal_loop-o3-noerrno
# if it is missing)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
bin="$repo/bench/out/ideal/ideal_loop-o3-noerrno"
steps=${1:-100}
if [ ! -x "$bin" ]; then
  mkdir -p "$(dirname "$bin")"
  g++ -O3 -fno-math-errno -std=c++11 -o "$bin" "$here/ideal_loop.cpp"
fi
rate() { grep RESULT | awk '{print $4}'; }
for v in split-def-fmv ideal-def; do
  alone=$("$bin" -n "$steps" -r 3 --only "$v" 2>&1 | rate)
  "$bin" -n "$steps" -r 3 --only "$v" > /tmp/pdfrac-conc-a.$$ 2>&1 &
  pa=$!
  "$bin" -n "$steps" -r 3 --only "$v" > /tmp/pdfrac-conc-b.$$ 2>&1
  wait $pa
  a=$(rate < /tmp/pdfrac-conc-a.$$)
  b=$(rate < /tmp/pdfrac-conc-b.$$)
  rm -f /tmp/pdfrac-conc-a.$$ /tmp/pdfrac-conc-b.$$
  awk -v v="$v" -v s="$alone" -v a="$a" -v b="$b" 'BEGIN {
    printf "%-14s alone %7.1f M bond updates/s; two at once %7.1f + %7.1f = %7.1f: %.2fx\n",
           v, s, a, b, a + b, (a + b) / s }'
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
