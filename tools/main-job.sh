#!/bin/bash
# The main job on a fresh Debian 12 machine: set up, build, and run the default example
# (examples/crack-branching on 2 MPI ranks), which writes its log, tip file and damage-map
# PNGs into examples/crack-branching/out/ (git-ignored).
#
#   tools/main-job.sh                    # the default LAMMPS version (tools/lammps-versions.sh)
#   tools/main-job.sh --lammps 2021      # another one: 2021, 2025, 2026 or a LAMMPS tree
#   tools/main-job.sh --lammps 2021 -DX=Y   # other arguments go to tools/build.sh (cmake)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/lammps-versions.sh
. "$here/tools/lammps-versions.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

lammps=()
build_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --lammps) lammps=(--lammps "${2:?--lammps needs 2021, 2025, 2026 or a path}"); shift 2 ;;
    --lammps=*) lammps=(--lammps "${1#--lammps=}"); shift ;;
    *) build_args+=("$1"); shift ;;
  esac
done
if [ ${#lammps[@]} -gt 0 ]; then
  # tools/find-lmp picks that build: a tag's build/lammps-<tag>, a tree's build/lammps-custom
  if pdfrac_lammps_known "${lammps[1]}"; then
    export PDFRAC_LAMMPS=${lammps[1]}
  else
    export PDFRAC_LAMMPS=custom
  fi
fi

"$here/tools/setup-debian.sh" ${lammps[@]+"${lammps[@]}"}
"$here/tools/build.sh" ${lammps[@]+"${lammps[@]}"} ${build_args[@]+"${build_args[@]}"}
LMP=$("$here/tools/find-lmp")
echo "main-job: running examples/crack-branching with $LMP"
LMP="$LMP" "$here/examples/crack-branching/run.sh"
