#!/usr/bin/env bash
# Builds the whole project with -fsanitize=address,undefined (no recovery: any finding aborts
# the program) in its own build directory and runs the full test suite there. Extra arguments
# go to ctest (e.g. -R coupler, -L python).
#
#   scripts/sanitize.sh [CTEST ARGS]     SANITIZE_BUILD_DIR=build-asan  SANITIZE=address,undefined
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
BUILD_DIR=${SANITIZE_BUILD_DIR:-build-asan}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSPHDEM_SANITIZE="${SANITIZE:-address,undefined}"
fi
nice cmake --build "$BUILD_DIR" -j "$(nproc)"
# Leaks are findings too; a report names the test through ctest's output. Timeouts are the
# suite's own (the sanitized programs run 2-3x slower; the deadlines inside are generous).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
start=$(date +%s)
# -LE validation: the validation harness's tests compare a Release build's figures with the
# baseline (another build's optimisation may round differently) and add nothing under a
# sanitizer that the solvers' own tests do not already run.
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" --timeout 900 -LE validation "$@"
echo "sanitize.sh: the suite passed under -fsanitize=${SANITIZE:-address,undefined} in $(( $(date +%s) - start )) s"
