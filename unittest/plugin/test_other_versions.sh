#!/bin/bash
# Loads the pdfracplugin.so of every other LAMMPS version built in this checkout
# (build/lammps-*/src/plugin/) into this lmp: each must end the deck at `plugin load` with
# an ERROR naming the plugin's version and the host's, and a non-zero exit status.
# Exit 77 (skipped) when no other version is built.
# Environment: LMP (the lmp executable), OWN_PLUGIN (this build's plugin), PDFRAC_DIR.
set -u
LMP=$(readlink -f "${LMP:?set LMP}")
own=$(readlink -f "${OWN_PLUGIN:?set OWN_PLUGIN}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
host=$("$LMP" -h | awk '/^Large-scale Atomic\/Molecular Massively Parallel Simulator/ { sub(/.*Simulator - /, ""); print; exit }')
found=0 failed=0
for plugin in "${PDFRAC_DIR:?set PDFRAC_DIR}"/build/*/src/plugin/pdfracplugin.so; do
  [ -f "$plugin" ] || continue
  [ "$(readlink -f "$plugin")" = "$own" ] && continue
  # the plugin's LAMMPS, from its build's cache: one of the host's own version loads
  src=$(sed -n 's/^LAMMPS_SOURCE_DIR:PATH=//p' "${plugin%/src/plugin/pdfracplugin.so}/CMakeCache.txt" 2>/dev/null)
  version=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$src/src/version.h" 2>/dev/null)
  [ -n "$version" ] || continue
  case "$host" in "$version"*) continue ;; esac
  found=$((found + 1))
  printf 'plugin load %s\npair_style pd/bond\n' "$plugin" > in.load
  "$LMP" -in in.load > out.txt 2>&1 < /dev/null
  rc=$?
  line=$(grep -m1 "ERROR" out.txt)
  if [ "$rc" -ne 0 ] && echo "$line" | grep -q "built for LAMMPS .* cannot run in this LAMMPS"; then
    echo "ok   $plugin in LAMMPS '$host': exit status $rc; $line"
  else
    echo "FAIL $plugin in LAMMPS '$host': exit status $rc"
    sed 's/^/     | /' out.txt | head -20
    failed=$((failed + 1))
  fi
done
if [ $found = 0 ]; then
  echo "skipped: no plugin of another LAMMPS version is built here (tools/build.sh --lammps 2021|2025|2026)"
  exit 77
fi
echo "$found other versions, $failed failed"
[ $failed = 0 ]
