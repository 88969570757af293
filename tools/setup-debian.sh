#!/bin/bash
# Installs the Debian packages PDFRAC needs and unpacks a LAMMPS source tree from Debian's
# source packages into third_party/lammps-<version>.
#
#   tools/setup-debian.sh                      # the default version (tools/lammps-versions.sh)
#   tools/setup-debian.sh --lammps 2021        # 2021 = 29 Sep 2021 (bookworm, Debian 12)
#   tools/setup-debian.sh --lammps 2025,2026   # 2025 = 4 Feb 2025 (trixie), 2026 = 4 Jul 2026 (sid)
#   tools/setup-debian.sh --lammps /path/to/lammps   # a tree of your own: only checked
#
# The source packages come through apt with a deb-src entry per suite whose URI and key are
# those of the machine's own Debian entry, in a private apt state under third_party/apt (the
# machine's package lists are left alone). Only the upstream .orig tarball is fetched: it is
# all a build needs, and it stays downloadable when a suite's Debian revision has moved on.
# Idempotent: a second call does nothing that is already done.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/lammps-versions.sh
. "$here/tools/lammps-versions.sh"

versions=""
while [ $# -gt 0 ]; do
  case "$1" in
    --lammps) versions="${versions:+$versions,}${2:?--lammps needs 2021, 2025, 2026 or a path}"; shift 2 ;;
    --lammps=*) versions="${versions:+$versions,}${1#--lammps=}"; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "setup-debian.sh: unknown argument '$1' (expected --lammps 2021|2025|2026|<path>)" >&2; exit 2 ;;
  esac
done
versions=${versions:-$PDFRAC_DEFAULT_LAMMPS}

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi

pkgs="build-essential cmake ccache git pkg-config dpkg-dev xz-utils \
  libopenmpi-dev openmpi-bin libfftw3-dev libpng-dev libjpeg-dev zlib1g-dev \
  libgtest-dev libgmock-dev python3 python3-dev python3-numpy python3-matplotlib \
  python3-sphinx chromium"
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  $SUDO apt-get update -qq
  echo "setup: installing$missing"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

# The machine's own Debian archive entry (deb822 .sources or one-line sources.list): its
# first URI and its key, for deb-src entries of other suites of the same archive.
machine_archive() {
  local f uri="" key=""
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    # the stanza that serves the 'main' component of a non-security Debian suite
    read -r uri key < <(awk '
      BEGIN { RS = ""; FS = "\n" }
      {
        u = ""; k = ""; s = ""; c = ""; t = ""
        for (i = 1; i <= NF; i++) {
          if ($i ~ /^URIs:/) { u = $i; sub(/^URIs:[ \t]*/, "", u); split(u, a, /[ \t]+/); u = a[1] }
          if ($i ~ /^Signed-By:/) { k = $i; sub(/^Signed-By:[ \t]*/, "", k) }
          if ($i ~ /^Suites:/) s = $i
          if ($i ~ /^Components:/) c = $i
          if ($i ~ /^Types:/) t = $i
        }
        if (t ~ /deb/ && c ~ /main/ && s !~ /security/ && u != "") { print u, k; exit }
      }' "$f") || true
    [ -n "$uri" ] && break
  done
  if [ -z "$uri" ] && [ -f /etc/apt/sources.list ]; then
    uri=$(awk '$1 == "deb" && $0 !~ /security/ && / main/ {
      for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) { print $i; exit } }' /etc/apt/sources.list)
  fi
  [ -n "$uri" ] || return 1
  [ -n "$key" ] || key=/usr/share/keyrings/debian-archive-keyring.gpg
  echo "$uri $key"
}

# fetch_lammps <tag> <dest>: the .orig tarball of the suite's lammps source package, unpacked
fetch_lammps() {
  local tag=$1 dest=$2 suite upstream version apt_dir archive uri key line url file size hash top
  suite=$(pdfrac_lammps_suite "$tag")
  upstream=$(pdfrac_lammps_upstream "$tag")
  archive=$(machine_archive) || {
    echo "setup: no Debian archive entry found in /etc/apt/sources.list(.d); cannot fetch LAMMPS" >&2
    exit 1
  }
  read -r uri key <<<"$archive"
  apt_dir="$here/third_party/apt/$suite"
  mkdir -p "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial" "$apt_dir/sources.list.d"
  cat >"$apt_dir/sources.list.d/$suite-src.sources" <<SRC
Types: deb-src
URIs: $uri
Suites: $suite
Components: main
Signed-By: $key
SRC
  local aptopts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$apt_dir/sources.list.d"
    -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir/cache"
    -o "Dir::State::status=/var/lib/dpkg/status" -o "APT::Sandbox::User=root")
  apt-get "${aptopts[@]}" -qq update
  # any Debian revision of the upstream release; a suite that has moved on is said so
  local offered
  offered=$(apt-cache "${aptopts[@]}" showsrc lammps 2>/dev/null | awk '/^Version:/ {print $2}')
  version=$(echo "$offered" | grep -F "$upstream-" | head -n1) || true
  if [ -z "$version" ]; then
    echo "setup: suite $suite no longer has lammps $upstream (it has: $(echo $offered))" >&2
    echo "setup: pass --lammps /path/to/your/lammps, or another of: $PDFRAC_LAMMPS_TAGS" >&2
    exit 1
  fi
  echo "setup: LAMMPS $tag: source package lammps $version from suite $suite"
  line=$(apt-get "${aptopts[@]}" source --print-uris "lammps=$version" 2>/dev/null | grep "\.orig\.tar\." | head -n1) || true
  [ -n "$line" ] || { echo "setup: apt gives no .orig tarball for lammps $version" >&2; exit 1; }
  # 'URL' file size SHA256:hash
  url=$(echo "$line" | awk '{print $1}' | tr -d "'")
  file=$(echo "$line" | awk '{print $2}')
  size=$(echo "$line" | awk '{print $3}')
  hash=$(echo "$line" | awk '{print $4}')
  local tarball="$apt_dir/cache/archives/$file"
  if [ ! -f "$tarball" ] || [ "$(stat -c %s "$tarball")" != "$size" ]; then
    /usr/lib/apt/apt-helper "${aptopts[@]}" download-file "$url" "$tarball" "$hash" >/dev/null
  fi
  rm -rf "$dest.partial"
  mkdir -p "$dest.partial"
  # trixie's tarball holds one top directory, sid's the tree itself
  tar -tf "$tarball" >"$dest.partial.list"
  top=$(awk -F/ '{print $1}' "$dest.partial.list" | sort -u)
  rm -f "$dest.partial.list"
  if [ "$(echo "$top" | wc -l)" = 1 ] && [ "$top" != src ]; then
    tar -xf "$tarball" -C "$dest.partial" --strip-components=1
  else
    tar -xf "$tarball" -C "$dest.partial"
  fi
  [ -f "$dest.partial/src/version.h" ] || { echo "setup: $file has no src/version.h" >&2; exit 1; }
  grep -q "#define LAMMPS_VERSION \"$(pdfrac_lammps_release "$tag")" "$dest.partial/src/version.h" || {
    echo "setup: $file is not LAMMPS $(pdfrac_lammps_release "$tag"): $(grep '#define LAMMPS_VERSION ' "$dest.partial/src/version.h")" >&2
    exit 1
  }
  rm -rf "$dest"
  mv "$dest.partial" "$dest"
  echo "setup: LAMMPS source in $dest ($(grep '#define LAMMPS_VERSION ' "$dest/src/version.h"))"
}

IFS=',' read -r -a wanted <<<"$versions"
for v in "${wanted[@]}"; do
  if pdfrac_lammps_known "$v"; then
    dest=$(pdfrac_lammps_src_dir "$here" "$v")
    [ -f "$dest/src/version.h" ] || fetch_lammps "$v" "$dest"
  elif [ -f "$v/src/version.h" ] && [ -d "$v/cmake" ]; then
    echo "setup: your LAMMPS tree $v ($(grep '#define LAMMPS_VERSION ' "$v/src/version.h"))"
  else
    echo "setup-debian.sh: --lammps '$v' is neither one of: $PDFRAC_LAMMPS_TAGS nor a LAMMPS source tree (no src/version.h and cmake/)" >&2
    exit 2
  fi
done
