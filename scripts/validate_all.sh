#!/usr/bin/env bash
# Every validation case, quick or full tier, checked against validation/baseline.json; builds
# first (scripts/build.sh) unless --no-build. See scripts/validate_all.py --help.
#
#   scripts/validate_all.sh                    # quick tier (CI): a few minutes, each case twice
#   scripts/validate_all.sh --tier full        # the published cases; rewrites VALIDATION.md
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
build=1
for a in "$@"; do
  if [ "$a" = --no-build ]; then build=0; else args+=("$a"); fi
done
for a in "${args[@]}"; do
  case $a in -h|--help|--docs-only|--check-docs) build=0 ;; esac
done
if [ $build = 1 ]; then
  log=$(mktemp)
  ./scripts/build.sh > "$log" 2>&1 || { cat "$log"; rm -f "$log"; echo "validate_all: the build failed" >&2; exit 2; }
  rm -f "$log"
fi
# Debian's interpreter: numpy, h5py and matplotlib (a python3 earlier on PATH may lack them).
exec /usr/bin/python3 scripts/validate_all.py "${args[@]}"
