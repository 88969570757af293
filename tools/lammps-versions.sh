# The LAMMPS versions PDFRAC is tested with, and where their trees and builds live.
# Sourced by tools/setup-debian.sh, tools/build.sh, tools/test.sh, tools/test-matrix.sh and
# tools/find-lmp. A tag names a LAMMPS release by its year; each comes from one Debian suite.
#
#   tag   LAMMPS release   Debian suite   source package (upstream part of the version)
#   2021  29 Sep 2021      bookworm       20220106.git7586adbb6a+ds1  (29 Sep 2021 Update 2)
#   2025  4 Feb 2025       trixie         20250204+dfsg.1
#   2026  4 Jul 2026       sid            20260704+dfsg

PDFRAC_LAMMPS_TAGS="2021 2025 2026"
# the README's commands use the newest
PDFRAC_DEFAULT_LAMMPS=${PDFRAC_DEFAULT_LAMMPS:-2026}

pdfrac_lammps_known() {
  case "$1" in 2021|2025|2026) return 0 ;; *) return 1 ;; esac
}
pdfrac_lammps_suite() {
  case "$1" in 2021) echo bookworm ;; 2025) echo trixie ;; 2026) echo sid ;; esac
}
pdfrac_lammps_upstream() {
  case "$1" in
    2021) echo "20220106.git7586adbb6a+ds1" ;;
    2025) echo "20250204+dfsg.1" ;;
    2026) echo "20260704+dfsg" ;;
  esac
}
# LAMMPS_VERSION of the tree's src/version.h
pdfrac_lammps_release() {
  case "$1" in 2021) echo "29 Sep 2021" ;; 2025) echo "4 Feb 2025" ;; 2026) echo "4 Jul 2026" ;; esac
}
# <repo> <tag>: the unpacked source tree
pdfrac_lammps_src_dir() { echo "$1/third_party/lammps-$2"; }
# <repo> <tag>: the build folder
pdfrac_build_dir() { echo "$1/build/lammps-$2"; }
