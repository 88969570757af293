#!/bin/bash
# Build the HTML documentation (doc/*.rst, Sphinx, warnings are errors) and check every local
# link and image of the built tree (tools/check_doc_links.py).
#
#   bash tools/build-docs.sh             # into build/doc-html (open build/doc-html/index.html)
#   bash tools/build-docs.sh DIR         # into DIR
#
# Needs sphinx-build (Debian: python3-sphinx, which tools/setup-debian.sh installs).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/build/doc-html}
sphinx=${SPHINX_BUILD:-$(command -v sphinx-build || true)}
if [ -z "$sphinx" ]; then
  echo "build-docs: sphinx-build not found (apt-get install python3-sphinx)" >&2
  exit 1
fi
rm -rf "$out"
"$sphinx" -W -q -b html -d "$out/.doctrees" "$here/doc" "$out"
echo "build-docs: HTML in $out"
python3 "$here/tools/check_doc_links.py" "$out"
