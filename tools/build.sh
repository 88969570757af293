#!/bin/bash
# Configure and build LAMMPS with PDFRAC compiled in, the plugin and the tests.
#
#   tools/build.sh                          # the default LAMMPS (tools/lammps-versions.sh)
#   tools/build.sh --lammps 2021            # one of the tested versions: 2021, 2025, 2026
#   tools/build.sh -DLAMMPS_SOURCE_DIR=/path/to/lammps   # your own tree, into build/lammps-custom
#
# The build folder is build/lammps-<tag> (PDFRAC_BUILD_DIR overrides it); tools/find-lmp
# prints where its lmp is. Other arguments go to cmake.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/lammps-versions.sh
. "$here/tools/lammps-versions.sh"

tag=""
cmake_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --lammps) tag=${2:?--lammps needs 2021, 2025, 2026 or a path}; shift 2 ;;
    --lammps=*) tag=${1#--lammps=}; shift ;;
    -DLAMMPS_SOURCE_DIR=*) tag=${1#-DLAMMPS_SOURCE_DIR=}; shift ;;
    *) cmake_args+=("$1"); shift ;;
  esac
done
tag=${tag:-$PDFRAC_DEFAULT_LAMMPS}
if pdfrac_lammps_known "$tag"; then
  src=$(pdfrac_lammps_src_dir "$here" "$tag")
  [ -f "$src/src/version.h" ] || "$here/tools/setup-debian.sh" --lammps "$tag"
  build=${PDFRAC_BUILD_DIR:-$(pdfrac_build_dir "$here" "$tag")}
elif [ -f "$tag/src/version.h" ]; then
  src=$(cd "$tag" && pwd)
  build=${PDFRAC_BUILD_DIR:-$(pdfrac_build_dir "$here" custom)}
else
  echo "build.sh: --lammps '$tag' is neither one of: $PDFRAC_LAMMPS_TAGS nor a LAMMPS source tree (no src/version.h)" >&2
  exit 2
fi

# cache hits across clones in other folders
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$here}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$src" ${cmake_args[@]+"${cmake_args[@]}"}
cmake --build "$build" -j "$(nproc)"
echo "build: $("$here/tools/find-lmp" "$build")"
