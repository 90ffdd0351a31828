#!/usr/bin/env bash
# Builds and runs the default test suite (unit, integration and reduced validation tests).
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
./scripts/build.sh
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" "$@"
