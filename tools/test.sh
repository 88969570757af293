#!/bin/bash
# The one command that sets up a fresh Debian 12 machine, builds everything and runs every
# test: Debian packages and a LAMMPS source tree (tools/setup-debian.sh), the build
# (tools/build.sh), then ctest in that build.
#
#   tools/test.sh                     # the default LAMMPS (4 Jul 2026)
#   tools/test.sh --lammps 2021       # another tested version: 2021, 2025, 2026
#   tools/test.sh --lammps /path/to/lammps   # your own tree
#
# Other arguments go to cmake. tools/test-matrix.sh runs this for every tested version.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/lammps-versions.sh
. "$here/tools/lammps-versions.sh"

tag=$PDFRAC_DEFAULT_LAMMPS
rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --lammps) tag=${2:?--lammps needs 2021, 2025, 2026 or a path}; shift 2 ;;
    --lammps=*) tag=${1#--lammps=}; shift ;;
    *) rest+=("$1"); shift ;;
  esac
done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$here/tools/setup-debian.sh" --lammps "$tag"
"$here/tools/build.sh" --lammps "$tag" ${rest[@]+"${rest[@]}"}
if pdfrac_lammps_known "$tag"; then
  build=${PDFRAC_BUILD_DIR:-$(pdfrac_build_dir "$here" "$tag")}
else
  build=${PDFRAC_BUILD_DIR:-$(pdfrac_build_dir "$here" custom)}
fi
cd "$build"
echo "test: LAMMPS $(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$(sed -n 's/^LAMMPS_SOURCE_DIR:PATH=//p' CMakeCache.txt)/src/version.h") in $build"
ctest --output-on-failure -j 2 --timeout 900
