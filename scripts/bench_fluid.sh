#!/usr/bin/env bash
# fluid_sph throughput: the dam break at ~20k, 80k, 320k and 1.3M particles, fixed work per
# point, on 1 and 2 threads. Prints particle-steps/s (fluid + wall particles), neighbours per
# fluid particle, bytes per particle (capacities of the particle arrays, scratch, cell grid and
# neighbour list) and particle-steps per CPU second; writes runs/bench/fluid.json.
# BENCH_FLUID=path overrides the binary. Extra arguments go to bench_fluid (e.g. --sizes 20000
# --particle-steps 1e7, --checksum). OpenMP threads spin briefly before sleeping
# (GOMP_SPINCOUNT=3000, as scripts/bench.sh, which says why) unless OMP_WAIT_POLICY or
# GOMP_SPINCOUNT is set.
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
if [ -z "${OMP_WAIT_POLICY:-}" ] && [ -z "${GOMP_SPINCOUNT:-}" ]; then
  export GOMP_SPINCOUNT=3000
fi
BIN=${BENCH_FLUID:-build/fluid_sph/bench_fluid}
mkdir -p runs/bench
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$BIN" --json runs/bench/fluid.json "$@"
