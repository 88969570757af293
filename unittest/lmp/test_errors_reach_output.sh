#!/bin/bash
# The lmp executable keeps an ERROR when its output goes to a file: an error of one rank
# (LAMMPS's Error::one, here an include file that cannot be opened) and an error of all
# ranks (a bad pair_style argument), on 1 rank and on 2; the ERROR line must be in the
# redirected output and in log.lammps, and the exit status non-zero.
# Environment: LMP (the lmp executable), MPIRUN (default mpirun).
set -u
LMP=$(readlink -f "${LMP:?set LMP to the lmp executable}")
MPIRUN=${MPIRUN:-mpirun}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

cat > in.one <<'IN'
units si
include /nonexistent/pdfrac/material.in
IN
cat > in.all <<'IN'
units si
atom_style peri
pair_style pd/bond model plane/strain/typo
IN

failed=0
check() {    # name, expected text, command...
  local name=$1 expect=$2
  shift 2
  rm -f log.lammps out.txt
  "$@" > out.txt 2>&1 < /dev/null
  local rc=$?
  local ok=1
  [ "$rc" -ne 0 ] || { echo "FAIL $name: exit status 0"; ok=0; }
  grep -q "ERROR.*$expect" out.txt || { echo "FAIL $name: no ERROR line in the output"; ok=0; }
  grep -q "ERROR.*$expect" log.lammps 2>/dev/null || { echo "FAIL $name: no ERROR line in log.lammps"; ok=0; }
  if [ $ok = 1 ]; then
    echo "ok   $name: exit status $rc; $(grep -m1 "ERROR" out.txt)"
  else
    failed=$((failed + 1))
    sed 's/^/     | /' out.txt | head -20
  fi
}

check "one rank's error, 1 rank" "Cannot open input script" "$LMP" -in in.one
check "one rank's error, 2 ranks" "Cannot open input script" "$MPIRUN" -np 2 "$LMP" -in in.one
check "all ranks' error, 1 rank" "pd/bond" "$LMP" -in in.all
check "all ranks' error, 2 ranks" "pd/bond" "$MPIRUN" -np 2 "$LMP" -in in.all

echo "$((4 - failed)) passed, $failed failed"
[ "$failed" -eq 0 ]
