#!/bin/bash
# PDFRAC: every benchmark in one command, then a markdown summary of their key numbers.
# Usage: bench/run-all.sh [--quick] [--only block,lps,scene,mpi,ideal,growth]
#   runs, in this order: the block benchmark with --threads 2 (bench/run-block.sh), the LPS
#   benchmark on the periodic and the free block (bench/lps/run.sh --boundary p,s), the scene
#   benchmark (bench/scene/run.sh), the MPI benchmark (bench/mpi/run.sh), bench/ideal/run.sh and
#   the growth benchmark (bench/growth/run.sh, into a fresh CSV in the output folder);
#   --quick: growth --quick, and short runs of the others (block and lps -n 50 -r 1, scene
#   -n 200 -r 1, mpi -var tend 5 -r 1, ideal -n 50 -r 1).
# Output: bench/out/all-<stamp>/ (each part's output, parts.tsv) and
#   bench/out/summary-<stamp>.md (markdown tables for doc/performance.rst). LMP=/path/to/lmp
#   overrides the binary. Exit status: 0 if every part passed, 1 if any failed (named at the end).
set -u
HERE="$(dirname "$(readlink -f "$0")")"
QUICK=0
ONLY="block,lps,scene,mpi,ideal,growth"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1; shift ;;
    --only) ONLY="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "usage: $0 [--quick] [--only block,lps,scene,mpi,ideal,growth]" >&2; exit 2 ;;
  esac
done
STAMP="$(date +%Y%m%d-%H%M%S)"
OUT="$HERE/out/all-$STAMP"
SUMMARY="$HERE/out/summary-$STAMP.md"
mkdir -p "$OUT"
: > "$OUT/parts.tsv"

if [ "$QUICK" = 1 ]; then
  BLOCK=(-n 50 -r 1); LPS=(-n 50 -r 1); SCENE=(-n 200 -r 1); MPI=(-var tend 5 -r 1)
  IDEAL=(-n 50 -r 1)
  GROWTH=(--quick --csv "$OUT/growth-quick.csv")
else
  BLOCK=(); LPS=(); SCENE=(); MPI=(); IDEAL=(); GROWTH=(--csv "$OUT/growth.csv")
fi

failed=()
part() {   # part NAME COMMAND...: run it, keep its output, note status, wall time and load
  local name="$1"; shift
  case ",$ONLY," in *",$name,"*) ;; *) return 0 ;; esac
  local l0 l1 t0 t1 rc cmd
  cmd="$*"
  cmd="${cmd//$HERE/bench}"
  echo "=== $name: $cmd  (output $OUT/$name.out)"
  l0="$(cut -d' ' -f1-3 /proc/loadavg)"
  t0="$(date +%s.%N)"
  "$@" > "$OUT/$name.out" 2>&1
  rc=$?
  t1="$(date +%s.%N)"
  l1="$(cut -d' ' -f1-3 /proc/loadavg)"
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$rc" "$(awk "BEGIN { print $t1 - $t0 }")" "$l0" "$l1" \
    "$cmd" >> "$OUT/parts.tsv"
  grep -E "^(OK|FAILED|ERROR|results:|csv:|log:)|speed ratio|speed-up|efficiency|package/ideal" \
    "$OUT/$name.out" | head -20 | sed 's/^/    /'
  if [ "$rc" != 0 ]; then
    failed+=("$name (exit $rc, output $OUT/$name.out)")
    echo "    $name FAILED: exit status $rc"
  fi
}

echo "PDFRAC run-all $STAMP$([ "$QUICK" = 1 ] && echo ' (--quick)'): outputs in $OUT"
part block  bash "$HERE/run-block.sh" --threads 2 "${BLOCK[@]}"
part lps    bash "$HERE/lps/run.sh" --boundary p,s "${LPS[@]}"
part scene  bash "$HERE/scene/run.sh" "${SCENE[@]}"
part mpi    bash "$HERE/mpi/run.sh" "${MPI[@]}"
part ideal  bash "$HERE/ideal/run.sh" "${IDEAL[@]}"
part growth bash "$HERE/growth/run.sh" "${GROWTH[@]}"

if ! /usr/bin/python3 "$HERE/summary.py" "$OUT" "$SUMMARY"; then
  failed+=("summary (bench/summary.py)")
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "FAILED: ${#failed[@]} part(s):"
  printf '  - %s\n' "${failed[@]}"
  exit 1
fi
echo "OK: all parts passed; summary $SUMMARY"
