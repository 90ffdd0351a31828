#!/usr/bin/env bash
# Throughput of solid_dem on a bonded plate: by default the 0.5 m x 0.22 m plate of r = 0.5 mm
# discs (127 k particles, 380 k bonds); with --sizes, plates of about that many discs (same
# aspect and radius). On each thread count prints particle-steps/s, bond-updates/s, neighbours
# per particle (bonds + contact candidates), bytes per particle (resident-set growth) and a
# displacement checksum; writes runs/bench/solid.json unless --json names another file.
#   scripts/bench_solid.sh [--sizes 10000,100000,1000000] [--particle-steps 2e7] [--steps N]
#                          [--threads 1,2] [--repeats 1] [--json F] [...]
# BUILD_DIR defaults to build. scripts/bench.sh runs this with the fluid and coupling benchmarks.
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
exe="$BUILD_DIR/solid_dem/bench_solid"
[ -x "$exe" ] || { echo "bench_solid: $exe not found; build first (scripts/build.sh)" >&2; exit 2; }
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
# Two threads on two cores only scale if nothing else runs: a descheduled OpenMP thread stalls
# every barrier of the step. Say so when the machine is busy.
load=$(cut -d' ' -f1 /proc/loadavg)
if awk -v l="$load" 'BEGIN { exit !(l > 0.5) }'; then
  echo "warning: load average $load before the run: other processes compete for the cores, so" \
       "multi-thread timings will be low" >&2
fi
json=()
[[ " $* " == *" --json "* ]] || { mkdir -p runs/bench; json=(--json runs/bench/solid.json); }
# A short spin before sleeping (as scripts/bench.sh, which says why): GCC's default spinning
# stalls every barrier when another process is runnable; passive waiting sleeps at each one.
# A caller's OMP_WAIT_POLICY or GOMP_SPINCOUNT is kept.
if [ -z "${OMP_WAIT_POLICY:-}" ] && [ -z "${GOMP_SPINCOUNT:-}" ]; then
  export GOMP_SPINCOUNT=3000
fi
exec "$exe" "${json[@]}" "$@"
