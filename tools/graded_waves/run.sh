#!/bin/bash
# Build and run tools/graded_waves: the energy a change of resolution reflects, for each
# bond rule of src/core/horizon_rule.h with and without the patch-test correction, over
# refinement ratios 2 and 4, both directions and pulse wavelengths of 5, 10 and 20
# horizons. Output: tools/graded_waves/out/table.txt (git-ignored). About 5 minutes on 1 core.
#   tools/graded_waves/run.sh [options of graded_waves for a single case]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src="$here/../../src"
out="$here/out"
mkdir -p "$out"
"${CXX:-g++}" -O3 -fno-math-errno -std=c++11 -Wall -I "$src" -o "$out/graded_waves" \
  "$here/graded_waves.cpp" "$src/core/graded_lattice.cpp" "$src/core/horizon_rule.cpp" \
  "$src/core/partial_volume.cpp"
if [ $# -gt 0 ]; then exec "$out/graded_waves" "$@"; fi
: > "$out/table.txt"
for ratio in 2 4; do
  for direction in cf fc; do
    for lambda in 5 10 20; do
      "$out/graded_waves" --ratio "$ratio" --lambda "$lambda" --direction "$direction" |
        tee -a "$out/table.txt"
    done
  done
done
