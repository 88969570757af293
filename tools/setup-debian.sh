#!/bin/bash
# Installs the Debian 12 packages PDFRAC needs and unpacks Debian's LAMMPS source
# (29 Sep 2021) into third_party/lammps-src unless it is already there.
# Idempotent: a second call does nothing that is already done.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dest=${PDFRAC_LAMMPS_SRC:-$here/third_party/lammps-src}

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi

pkgs="build-essential cmake ccache git pkg-config dpkg-dev xz-utils \
  libopenmpi-dev openmpi-bin libfftw3-dev libpng-dev libjpeg-dev zlib1g-dev \
  libgtest-dev libgmock-dev python3 python3-numpy python3-matplotlib"
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done

src_list=/etc/apt/sources.list.d/pdfrac-deb-src.sources
need_src=0
[ -f "$dest/src/version.h" ] || need_src=1
if [ "$need_src" = 1 ] && [ ! -f "$src_list" ]; then
  # same archive as the machine's binary sources, but for source packages
  $SUDO tee "$src_list" >/dev/null <<SRC
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
fi

if [ -n "$missing" ] || [ "$need_src" = 1 ]; then
  $SUDO apt-get update -qq
fi
if [ -n "$missing" ]; then
  echo "setup: installing$missing"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

if [ "$need_src" = 1 ]; then
  work=$(mktemp -d)
  (cd "$work" && apt-get source --download-only lammps >/dev/null)
  orig=$(ls "$work"/lammps_*.orig.tar.* | head -n1)
  mkdir -p "$dest"
  tar -xf "$orig" -C "$dest" --strip-components=1
  rm -rf "$work"
  echo "setup: LAMMPS source in $dest ($(grep LAMMPS_VERSION "$dest/src/version.h"))"
fi
