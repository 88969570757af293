#!/bin/bash
# A refactoring changes no result: short runs of every example with two LAMMPS binaries,
# and their thermo output compared bit for bit.
#
#   tools/compare-examples.sh OLD_LMP NEW_LMP [OUTDIR]
#
# Each binary may be "env LD_LIBRARY_PATH=... /path/lmp" (quoted). The runs are serial, on
# 2 MPI ranks and with 2 OpenMP threads (-sf omp), from copies of the inputs (next to them,
# removed at the end) whose thermo output has all 17 digits. Lines that hold timings or
# memory sizes are left out of the comparison. The exit status is the number of runs whose output differs.
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
old=${1:?usage: compare-examples.sh OLD_LMP NEW_LMP [OUTDIR]}
new=${2:?usage: compare-examples.sh OLD_LMP NEW_LMP [OUTDIR]}
out=${3:-$(mktemp -d /tmp/pdfrac-compare.XXXXXX)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1

# name | folder | input and variables
runs=(
  "peri|peri-compare|-in in.peri-compare"
  "peri-pd|peri-compare|-in in.peri-compare -var style pd"
  "branching|crack-branching|-in in.crack-branching -var m 3 -var delta 2.0e-3 -var tend 10 -var images 0"
  "sent|j-integral|-in in.sent"
  "composite25|composite|-in in.composite -var phi 25 -var tend 5 -var images 0"
  "composite45|composite|-in in.composite -var phi 45 -var case B -var sigma 33e6 -var tend 5 -var images 0"
  "impact|impact|-in in.impact -var tmax 3"
  "branching-graded|crack-branching|-in in.crack-branching-graded -var delta 2.0e-3 -var tend 10 -var images 0"
  "branching-graded-nopatch|crack-branching|-in in.crack-branching-graded -var delta 2.0e-3 -var tend 10 -var images 0 -var patch no"
  "impact-graded|impact|-in in.impact-graded -var nlev 1 -var dx0 0.75e-3 -var L 0.03 -var rf 4.5e-3 -var absorb 5e-3 -var tmax 3 -var dumps 0 -var stencil no"
  "impact-graded-stencil|impact|-in in.impact-graded -var nlev 1 -var dx0 0.75e-3 -var L 0.03 -var rf 4.5e-3 -var absorb 5e-3 -var tmax 3 -var dumps 0 -var stencil yes"
)
modes=("serial|" "mpi2|mpirun -np 2 --oversubscribe" "omp2|OMP2")

# the inputs with thermo at full precision: every float format of thermo_modify as %.17g,
# and one after a one-line thermo_style where the input has no thermo_modify
full_precision() {    # folder input
  local src=$here/examples/$1/$2 dst=$here/examples/$1/.cmp17.$2
  if grep -q '^thermo_modify' "$src"; then
    sed -E 's/(^thermo_modify.*format float )%[.0-9]+g/\1%.17g/' "$src" >"$dst"
  else
    sed -E '/^thermo_style[^&]*$/a thermo_modify format float %.17g' "$src" >"$dst"
  fi
  echo "$dst"
}
trap 'rm -f "$here"/examples/*/.cmp17.in.*' EXIT

run_one() {    # lmp tag name folder args launcher
  local lmp=$1 tag=$2 name=$3 dir=$4 args=$5 launch=$6
  local log=$out/$tag/$name.log
  mkdir -p "$out/$tag" "$out/o"
  local extra=""
  if [ "$launch" = OMP2 ]; then launch=""; extra="-sf omp -pk omp 2"; fi
  (cd "$here/examples/$dir" && $launch $lmp $args $extra -var outdir "$out/o" \
      -log "$log" -screen none >/dev/null 2>&1)
  # thermo and result lines, without timings
  grep -v -E 'Loop time|Per MPI rank memory|Performance:| CPU = |CPU use|Total wall time|Memory usage|MPI task timing|Thread timing|OpenMP|^Section|^-----|^[A-Za-z]+ +\||^(Nlocal|Nghost|Neighs|FullNghs|Histogram|Ave neighs|Total # of|Neighbor list builds|Dangerous builds)|^ *[0-9.]+ seconds|Total time|^  .*[0-9] (s|ms)$' \
      "$log" >"$log.cmp"
}

bad=0
for mode in "${modes[@]}"; do
  mtag=${mode%%|*}; launch=${mode#*|}
  for r in "${runs[@]}"; do
    IFS='|' read -r name dir args <<<"$r"
    # (pd/bond's stencil is not for threads: -sf omp with stencil yes is an ERROR)
    if [ "$mtag" = omp2 ] && [[ "$args" == *"stencil yes"* ]]; then continue; fi
    input=$(echo "$args" | sed -E 's/^-in ([^ ]+).*/\1/')
    full_precision "$dir" "$input" >/dev/null
    args=$(echo "$args" | sed -E "s/^-in [^ ]+/-in .cmp17.$input/")
    run_one "$old" "old-$mtag" "$name" "$dir" "$args" "$launch"
    run_one "$new" "new-$mtag" "$name" "$dir" "$args" "$launch"
    a=$out/old-$mtag/$name.log.cmp b=$out/new-$mtag/$name.log.cmp
    n=$(grep -c -E '^ *[0-9]+ +[-0-9]' "$a")
    if [ ! -s "$a" ] || grep -q "^ERROR" "$a" "$b"; then
      echo "$mtag $name: ERROR in a run (see $out/*-$mtag/$name.log)"; bad=$((bad + 1))
    elif cmp -s "$a" "$b"; then
      echo "$mtag $name: identical ($n thermo lines)"
    else
      echo "$mtag $name: DIFFERENT ($n thermo lines; diff $a $b)"; bad=$((bad + 1))
    fi
  done
done
echo "compare-examples: $bad run(s) differ; logs in $out"
exit $bad
