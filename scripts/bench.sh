#!/usr/bin/env bash
# The whole benchmark in one command: fluid (dam break), solid (bonded plate) and the coupling
# exchange (real hub + participants vs a raw ZeroMQ relay of the same bytes), on 1 and 2
# threads, with the machine and its load average. Prints one table and writes
# OUT/bench.json (and OUT/fluid.json, solid.json, exchange.json, exchange_one_cpu.json: the same
# exchange with every thread on CPU 0, as run_coupled.sh places one-thread sides; the raw outputs).
#
#   scripts/bench.sh [--build DIR] [--out DIR] [--threads 1,2] [--only fluid,solid,exchange]
#                    [--fluid-sizes 20000,80000,320000,1300000] [--fluid-particle-steps 2e7]
#                    [--solid-sizes 10000,100000,1000000] [--solid-particle-steps 2e7]
#                    [--exchange-sizes 100,1000,10000,100000] [--exchange-repeats 3]
#                    [--repeats 3] [--quick] [--no-build]
#
# --build: build directory (default build; configured Release and the three bench targets built
# first unless --no-build). --out: default runs/bench. --repeats: fluid and solid runs per point
# (the fastest is kept; fluid alternates the thread counts between runs). --quick: small sizes, a minute or so, to check the command itself.
# About 5-10 min on 2 cores. Timings on a shared machine are low and noisy: the load average is
# recorded before and after each part; compare figures from one quiet machine only.
set -euo pipefail
self=$(realpath "$0")
cd "$(dirname "$0")/.."
usage() { sed -n '2,18p' "$self" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }

build=build
out=runs/bench
threads=1,2
only=fluid,solid,exchange
fluid_sizes=20000,80000,320000,1300000
fluid_ps=2e7
solid_sizes=10000,100000,1000000
solid_ps=2e7
exchange_sizes=100,1000,10000,100000
exchange_repeats=3
repeats=3
do_build=1
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --fluid-sizes) fluid_sizes=$2; shift 2 ;;
    --fluid-particle-steps) fluid_ps=$2; shift 2 ;;
    --solid-sizes) solid_sizes=$2; shift 2 ;;
    --solid-particle-steps) solid_ps=$2; shift 2 ;;
    --exchange-sizes) exchange_sizes=$2; shift 2 ;;
    --exchange-repeats) exchange_repeats=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --quick)
      fluid_sizes=5000,20000; fluid_ps=2e6; solid_sizes=5000,20000; solid_ps=2e6
      exchange_sizes=100,10000; exchange_repeats=1; repeats=1; shift ;;
    --no-build) do_build=0; shift ;;
    -h|--help) usage 0 ;;
    *) echo "bench: unknown option '$1'" >&2; usage ;;
  esac
done
wants() { [[ ",$only," == *",$1,"* ]]; }

if [ "$do_build" = 1 ]; then
  if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  targets=()
  wants fluid && targets+=(bench_fluid)
  wants solid && targets+=(bench_solid)
  wants exchange && targets+=(bench_exchange)
  [ ${#targets[@]} -eq 0 ] || cmake --build "$build" --target "${targets[@]}" | tail -1
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
[ "$build_type" = Release ] || echo "bench: warning: $build is a '${build_type:-unknown}' build, not Release" >&2

mkdir -p "$out"
loadavg() { cut -d' ' -f1-3 /proc/loadavg; }
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs || true)
echo "machine: ${cpu:-unknown CPU}, $(nproc) cores, load average $(loadavg)"
declare -A load_before load_after wall
# OpenMP waiting: a short spin, then sleep. GCC's default spin (300 000 rounds, ~ms) collapses
# 2-thread throughput whenever another process is runnable (solid_dem/README.md); passive
# waiting sleeps at every barrier, and at 20 k fluid particles (a 2-thread step ~1.6 ms, 6
# barriers) that left the cores 14 % idle (/proc/stat). GOMP_SPINCOUNT=3000, alternating runs,
# quiet VM: fluid 20 k on 2 threads 12.4-12.6 M against 12.0-12.1 M passive; solid 10 k 24-29 M
# against 21 M. A caller's OMP_WAIT_POLICY or GOMP_SPINCOUNT is kept.
if [ -z "${OMP_WAIT_POLICY:-}" ] && [ -z "${GOMP_SPINCOUNT:-}" ]; then
  export GOMP_SPINCOUNT=3000
fi

run_part() {  # name, command...
  local name=$1; shift
  echo
  echo "== $name: $*"
  load_before[$name]=$(loadavg)
  local t0=$SECONDS
  "$@"
  wall[$name]=$((SECONDS - t0))
  load_after[$name]=$(loadavg)
}
rm -f "$out/fluid.json" "$out/solid.json" "$out/exchange.json" "$out/exchange_one_cpu.json"
if wants fluid; then
  run_part fluid "${BENCH_FLUID:-$build/fluid_sph/bench_fluid}" --sizes "$fluid_sizes" \
    --threads "$threads" --particle-steps "$fluid_ps" --repeats "$repeats" --json "$out/fluid.json"
fi
if wants solid; then
  run_part solid "$build/solid_dem/bench_solid" --sizes "$solid_sizes" --threads "$threads" \
    --particle-steps "$solid_ps" --repeats "$repeats" --json "$out/solid.json"
fi
if wants exchange; then
  run_part exchange "$build/coupler/bench_exchange" --sizes "$exchange_sizes" \
    --repeats "$exchange_repeats" --json "$out/exchange.json"
  # Again with the hub and both sides on one CPU, as run_coupled.sh runs one-thread sides.
  run_part exchange_one_cpu "$build/coupler/bench_exchange" --sizes "$exchange_sizes" \
    --repeats "$exchange_repeats" --cpu 0 --codec false --json "$out/exchange_one_cpu.json"
fi

# One JSON and one table.
loads=""
for p in fluid solid exchange exchange_one_cpu; do
  [ -n "${wall[$p]:-}" ] || continue
  loads+="$p|${load_before[$p]}|${load_after[$p]}|${wall[$p]};"
done
/usr/bin/python3 - "$out" "$cpu" "$(nproc)" "$(loadavg)" "$loads" "$build" \
  "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" <<'PY'
import json, os, platform, sys, time
out, cpu, cores, load_end, loads, build, commit = sys.argv[1:8]
def floats(s):
    return [float(x) for x in s.split()]
parts = {}
for item in filter(None, loads.split(";")):
    name, before, after, secs = item.split("|")
    parts[name] = {"load_average_before": floats(before), "load_average_after": floats(after),
                   "wall_s": float(secs)}
def load(name):
    p = os.path.join(out, name + ".json")
    return json.load(open(p)) if os.path.exists(p) else None
fluid, solid, exch = load("fluid"), load("solid"), load("exchange")
exch1 = load("exchange_one_cpu")
doc = {
    "machine": {"cpu": cpu, "cores": int(cores), "kernel": platform.release(),
                "load_average_end": floats(load_end)},
    "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    "commit": commit, "build": build,
    "omp_wait_policy": os.environ.get("OMP_WAIT_POLICY"),
    "gomp_spincount": os.environ.get("GOMP_SPINCOUNT"),
    "parts": parts,
}
def speedups(rows, key):
    base = {}
    for r in rows:
        base.setdefault(r[key], r["particle_steps_per_s"])
        r["speedup"] = r["particle_steps_per_s"] / base[r[key]]
if fluid:
    rows = []
    for r in fluid["results"]:
        rows.append({"particles": r["particles"], "fluid_particles": r.get("fluid"),
                     "threads": r["threads"], "steps": r["steps"],
                     "particle_steps_per_s": r["particle_steps_per_s"],
                     "neighbours": r.get("neighbours"),
                     "bytes_per_particle": r.get("bytes_per_particle")})
    speedups(rows, "particles")
    doc["fluid"] = rows
if solid:
    rows = [dict(r) for r in solid["results"]]
    speedups(rows, "particles")
    doc["solid"] = rows
if exch:
    doc["exchange"] = exch["results"]
    doc["exchange_target_ratio"] = 1.5
if exch1:
    doc["exchange_one_cpu"] = exch1["results"]
json.dump(doc, open(os.path.join(out, "bench.json"), "w"), indent=1)

def fmt(v, spec):
    return "null" if v is None else format(v, spec)
print(f"\nmachine: {cpu}, {cores} cores; commit {commit}; OMP_WAIT_POLICY={doc['omp_wait_policy']}"
      f", GOMP_SPINCOUNT={doc['gomp_spincount']}")
for name, p in parts.items():
    print(f"  {name:9s} {p['wall_s']:5.0f} s, load average before {p['load_average_before']}"
          f" after {p['load_average_after']}")
if fluid:
    print("\nfluid (dam break; fluid + wall particles)")
    print(f"{'particles':>10s} {'threads':>7s} {'steps':>6s} {'part-steps/s':>13s} {'speedup':>7s}"
          f" {'neighbours':>10s} {'bytes/part':>10s}")
    for r in doc["fluid"]:
        print(f"{r['particles']:10.0f} {r['threads']:7d} {r['steps']:6d} "
              f"{r['particle_steps_per_s']:13.3e} {r['speedup']:7.2f} "
              f"{fmt(r['neighbours'], '10.1f'):>10s} {fmt(r['bytes_per_particle'], '10.0f'):>10s}")
if solid:
    print("\nsolid (bonded plate; neighbours = bonds + contact candidates; bytes = RSS growth)")
    print(f"{'particles':>10s} {'threads':>7s} {'steps':>6s} {'part-steps/s':>13s} {'speedup':>7s}"
          f" {'bond-upd/s':>11s} {'neighbours':>10s} {'bytes/part':>10s}")
    for r in doc["solid"]:
        print(f"{r['particles']:10d} {r['threads']:7d} {r['steps']:6d} "
              f"{r['particle_steps_per_s']:13.3e} {r['speedup']:7.2f} "
              f"{r['bond_updates_per_s']:11.3e} {r['neighbours']:10.2f} "
              f"{r['bytes_per_particle']:10.0f}")
for title, ex in (("", exch), (", everything on CPU 0 as run_coupled.sh runs one-thread sides", exch1)):
    if not ex:
        continue
    print(f"\ncoupling exchange per window, zero compute{title} (best of {ex['repeats']} blocks;"
          " target coupled/raw <= 1.5)")
    print(f"{'interface':>10s} {'state B':>10s} {'forces B':>9s} {'raw med':>10s} {'raw p90':>10s}"
          f" {'coupled med':>12s} {'coupled p90':>12s} {'ratio':>6s} {'ratio90':>7s}")
    for r in ex["results"]:
        us = lambda x: f"{1e6 * x:8.1f}us"
        print(f"{r['interface_particles']:10d} {r['state_bytes']:10d} {r['forces_bytes']:9d} "
              f"{us(r['raw']['median_s']):>10s} {us(r['raw']['p90_s']):>10s} "
              f"{us(r['coupled']['median_s']):>12s} {us(r['coupled']['p90_s']):>12s} "
              f"{r['ratio_median']:6.2f} {r['ratio_p90']:7.2f}")
print(f"\nwritten: {os.path.join(out, 'bench.json')}")
PY
