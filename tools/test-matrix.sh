#!/bin/bash
# Builds PDFRAC against every tested LAMMPS version and runs, for each: the whole ctest
# suite, examples/peri-compare (peri/pmb against pd/bond compat pmb: forces before contact,
# broken bonds at the last step) and the block benchmark (forces equal, speed ratio). Prints
# a table and writes it to build/test-matrix.md.
#
#   tools/test-matrix.sh                       # 2021 2025 2026
#   tools/test-matrix.sh --lammps 2021,2026    # a subset
#   tools/test-matrix.sh --steps 1000          # peri-compare steps (default 300)
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/lammps-versions.sh
. "$here/tools/lammps-versions.sh"

versions=${PDFRAC_LAMMPS_TAGS// /,}
steps=300
while [ $# -gt 0 ]; do
  case "$1" in
    --lammps) versions=${2:?}; shift 2 ;;
    --steps) steps=${2:?}; shift 2 ;;
    *) echo "test-matrix.sh: unknown argument '$1' (expected --lammps LIST, --steps N)" >&2; exit 2 ;;
  esac
done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
logs="$here/build/matrix-logs"
mkdir -p "$logs"
table="$here/build/test-matrix.md"
{
  echo "| LAMMPS | tests passed | skipped | peri-compare: broken bonds peri/pmb = pd/bond (step $steps) | block benchmark: forces, speed ratio | wall time |"
  echo "|---|---|---|---|---|---|"
} >"$table"
status=0
IFS=',' read -r -a wanted <<<"$versions"
for tag in "${wanted[@]}"; do
  start=$(date +%s)
  release=$(pdfrac_lammps_release "$tag")
  echo "=== LAMMPS $release ($tag)"
  tests="build failed" skipped="-" compare="-" block="-"
  if "$here/tools/setup-debian.sh" --lammps "$tag" >"$logs/setup-$tag.log" 2>&1 &&
      "$here/tools/build.sh" --lammps "$tag" >"$logs/build-$tag.log" 2>&1; then
    build=$(pdfrac_build_dir "$here" "$tag")
    (cd "$build" && ctest -j 2 --timeout 900 >"$logs/ctest-$tag.log" 2>&1)
    summary=$(grep -E "tests passed, [0-9]+ tests failed out of" "$logs/ctest-$tag.log")
    total=$(echo "$summary" | sed -E 's/.*out of ([0-9]+).*/\1/')
    nfail=$(echo "$summary" | sed -E 's/.*passed, ([0-9]+) tests failed.*/\1/')
    nskip=$(grep -c "\*\*\*Skipped" "$logs/ctest-$tag.log")
    tests="$((total - nfail - nskip)) of $total"
    skipped=$nskip
    [ "$nfail" = 0 ] || status=1
    lmp=$("$here/tools/find-lmp" "$tag")
    out="out/matrix-$tag"
    if LMP=$lmp /usr/bin/python3 "$here/examples/peri-compare/compare.py" --nsteps "$steps" --no-timing \
        --report 0 "$steps" --out "$out" >"$logs/peri-compare-$tag.log" 2>&1; then
      ok=yes
    else
      ok=no
      status=1
    fi
    # the table's last row: step contact frel fmax dx nd_pmb nd_pd nk_pmb nk_pd ...
    row=$(grep -E "^ *$steps +(no|yes|\?) " "$logs/peri-compare-$tag.log" | tail -n1)
    compare="$ok: $(echo "$row" | awk '{print $8 " = " $9}')"
    if LMP=$lmp "$here/bench/run-block.sh" -n 50 -r 1 --out "$here/bench/out/matrix-$tag" \
        >"$logs/block-$tag.log" 2>&1; then
      block="equal, $(grep -o "loop time pmb / pd): [0-9.]*x" "$logs/block-$tag.log" | awk '{print $NF}')"
    else
      block="FAILED"
      status=1
    fi
  else
    status=1
  fi
  wall=$(( $(date +%s) - start ))
  echo "| $release | $tests | $skipped | $compare | $block | $((wall / 60)) min $((wall % 60)) s |" | tee -a "$table"
done
echo
cat "$table"
echo "(logs in $logs)"
exit $status
