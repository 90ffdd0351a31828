#!/usr/bin/env bash
# Throughput of solid_dem on a large bonded plate (default 0.5 m x 0.22 m of r = 0.5 mm discs:
# 127 k particles, 380 k bonds), a fixed number of steps on 1 and 2 threads. Prints
# particle-steps/s and bond-updates/s and a displacement checksum per thread count.
#   scripts/bench_solid.sh [--steps 200] [--threads 1,2] [...]   (BUILD_DIR defaults to build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
exe="$BUILD_DIR/solid_dem/bench_solid"
[ -x "$exe" ] || { echo "bench_solid: $exe not found; build first (scripts/build.sh)" >&2; exit 2; }
grep -m1 "model name" /proc/cpuinfo || true
echo "cores: $(nproc)"
# Two threads on two cores only scale if nothing else runs: a descheduled OpenMP thread stalls
# every barrier of the step. Say so when the machine is busy.
load=$(cut -d' ' -f1 /proc/loadavg)
if awk -v l="$load" 'BEGIN { exit !(l > 0.5) }'; then
  echo "warning: load average $load before the run: other processes compete for the cores, so" \
       "multi-thread timings will be low" >&2
fi
# Passive waiting: with the default spinning, one other runnable process on the machine (the
# coupled stack runs three) stalls every barrier; with 127 k particles a phase lasts ~1 ms, so
# sleeping threads cost nothing measurable when the cores are free.
OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} exec "$exe" "$@"
