#!/usr/bin/env bash
# Dam-break validation: runs fluid_sph (default case; --all adds the resolution and
# smoothing-length variants), prints the front table, writes runs/validation/dam_break/.
# FLUID_SPH=path overrides the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
exec /usr/bin/python3 scripts/validate_dam_break.py "$@"
