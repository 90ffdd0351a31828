#!/usr/bin/env bash
# Still-tank validation (both kernels): runs fluid_sph, prints the tables, writes
# runs/validation/still_tank/{summary.json,*.png}. FLUID_SPH=path overrides the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
exec /usr/bin/python3 scripts/validate_still_tank.py "$@"
