#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang and -fsanitize=fuzzer,address,undefined in
# their own build directory, makes a seed corpus from configs/ and real protocol messages, and
# runs each target for a bounded time. A crash, sanitizer report, leak or timeout is a finding:
# its reproducer lands in $FUZZ_DIR/findings/<target>/ and the script exits 4.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET]        (default $FUZZ_SECONDS or 60)
#   FUZZ_BUILD_DIR=build-fuzz  FUZZ_JOBS=1  SEED_BUILD=build (solvers that give real messages)
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-${FUZZ_SECONDS:-60}}
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
SEED_BUILD=${SEED_BUILD:-build}
FUZZ_DIR=$BUILD_DIR/fuzzing
TARGETS=(fuzz_envelope fuzz_config)

# SPHDEM_FLUID_CLONES=OFF: clang 14 emits no resolver for target_clones on templates (the
# AVX2 copies of fluid_sph's loops), so fuzz_config would not link; parsing does not need them.
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSPHDEM_FUZZ=ON -DSPHDEM_BUILD_TESTS=OFF -DSPHDEM_FLUID_CLONES=OFF
fi
nice cmake --build "$BUILD_DIR" -j "$(nproc)" --target "${TARGETS[@]}" sphdem_proto_python

# Seeds: the case files, and the messages our solvers really send (when a build has them).
export SPHDEM_PROTO_PYTHON=$PWD/$BUILD_DIR/python/generated
seed_args=()
if [ -x "$SEED_BUILD/solid_dem/solid_dem" ] && [ -x "$SEED_BUILD/fluid_sph/fluid_sph" ]; then
  seed_args=(--build "$SEED_BUILD")
fi
rm -rf "$FUZZ_DIR/seeds"
/usr/bin/python3 fuzz/make_seeds.py "$FUZZ_DIR/seeds" "${seed_args[@]}"

declare -A SEEDS=([fuzz_envelope]=envelope [fuzz_config]=config)
status=0
summary=()
for t in "${TARGETS[@]}"; do
  corpus=$FUZZ_DIR/corpus/$t
  findings=$FUZZ_DIR/findings/$t
  mkdir -p "$corpus" "$findings"
  log=$FUZZ_DIR/$t.log
  echo "fuzz.sh: $t for ${SECONDS_PER_TARGET} s (log $log)"
  start=$(date +%s)
  set +e
  # -rss_limit_mb: a message may be up to 64 MiB; -timeout: one input taking 10 s is a hang.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    nice "$BUILD_DIR/fuzz/$t" "$corpus" "$FUZZ_DIR/seeds/${SEEDS[$t]}" \
    -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$findings/" -print_final_stats=1 > "$log" 2>&1
  rc=$?
  set -e
  elapsed=$(( $(date +%s) - start ))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  n_found=$(find "$findings" -type f | wc -l)
  line="$t: ${runs:-?} executions in ${elapsed} s, coverage ${cov:-?} edges, corpus $(ls "$corpus" | wc -l) inputs, findings $n_found"
  if [ $rc -ne 0 ] || [ "$n_found" -ne 0 ]; then
    line="$line (exit $rc) -- FINDING, see $log and $findings/"
    grep -m1 -E "ERROR: |runtime error|Assertion|a refusal|abort" "$log" || true
    status=4  # a check failed (README, exit codes)
  fi
  echo "fuzz.sh: $line"
  summary+=("$line")
done
printf '%s\n' "${summary[@]}" > "$FUZZ_DIR/summary.txt"
echo "fuzz.sh: summary in $FUZZ_DIR/summary.txt"
exit $status
