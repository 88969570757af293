#!/bin/bash
# PDFRAC growth benchmark: pd/bond time per step and memory vs nodes (1e4..1e6) and m (2..6).
# Usage: bench/growth/run.sh [--quick] [--sizes 1e4,3e4] [--m 2,3] [--steps auto|N] [--np N]
#        [--mem-limit GB] [--force] [--dry-run] ...   (LMP=/path/to/lmp overrides the binary)
# See bench/growth/README.md. Exits non-zero if a run failed or failed a check.
exec /usr/bin/python3 "$(dirname "$(readlink -f "$0")")/growth.py" "$@"
