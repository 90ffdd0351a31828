#!/usr/bin/env bash
# fluid_sph throughput: the dam break at ~20k, 80k and 320k particles, fixed work per point,
# on 1 and 2 threads. Prints particle-steps/s (fluid + wall particles) and neighbours per fluid
# particle; writes runs/bench/fluid.json. BENCH_FLUID=path overrides the binary. Extra
# arguments go to bench_fluid (e.g. --sizes 20000 --particle-steps 1e7).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BENCH_FLUID:-build/fluid_sph/bench_fluid}
mkdir -p runs/bench
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$BIN" --json runs/bench/fluid.json "$@"
