#!/usr/bin/env bash
# Launches a coupled run: the coupler, fluid_sph and solid_dem on one case file.
#
#   scripts/run_coupled.sh CASE.toml [--out DIR] [--threads N] [--build DIR] [-- extra args]
#
# Each program's log goes to DIR/<program>.log (DIR defaults to runs/<case file name>). The
# coupler's progress is shown while it runs. If any of the three exits non-zero the others are
# stopped, the failing one is named with the tail of its log, and the script exits non-zero.
set -uo pipefail

usage() { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[ $# -ge 1 ] || usage
case_file=$1; shift
[ -f "$case_file" ] || { echo "run_coupled: case file '$case_file' not found" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
out="runs/$(basename "${case_file%.toml}")"
build="$root/build"
threads=${OMP_NUM_THREADS:-1}
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage ;;
    *) echo "run_coupled: unknown option '$1'" >&2; usage ;;
  esac
done
# [coupling] solid_program picks the solid: solid_dem, or LAMMPS through the Python participant.
solid_program=$(/usr/bin/python3 -c 'import sys, tomllib
print(tomllib.load(open(sys.argv[1], "rb")).get("coupling", {}).get("solid_program", "solid_dem"))' \
  "$case_file") || { echo "run_coupled: cannot read [coupling] of '$case_file'" >&2; exit 2; }
for p in coupler/coupler fluid_sph/fluid_sph solid_dem/solid_dem; do
  [ -x "$build/$p" ] || { echo "run_coupled: $build/$p not built (run scripts/build.sh)" >&2; exit 2; }
done
mkdir -p "$out" || { echo "run_coupled: cannot create run directory '$out'" >&2; exit 2; }
rm -f "$out/coupler.ipc"
cp "$case_file" "$out/case.toml"

declare -A pid_of name_of
start() {  # start NAME COMMAND...
  local name=$1; shift
  "$@" >"$out/$name.out" 2>&1 &
  pid_of[$name]=$!
  name_of[$!]=$name
}
stop_all() {
  for n in "${!pid_of[@]}"; do kill "${pid_of[$n]}" 2>/dev/null; done
  sleep 1
  for n in "${!pid_of[@]}"; do kill -9 "${pid_of[$n]}" 2>/dev/null; done
}
trap 'echo "run_coupled: interrupted, stopping all" >&2; stop_all; exit 130' INT TERM

t0=$(date +%s%N)
start coupler "$build/coupler/coupler" "$case_file" --out "$out" "${extra[@]}"
start fluid "$build/fluid_sph/fluid_sph" "$case_file" --coupled --out "$out" --threads "$threads" "${extra[@]}"
if [ "$solid_program" = lammps ]; then
  start solid env SPHDEM_PROTO_PYTHON="$build/python/generated" /usr/bin/python3 \
    "$root/solid_lammps/lammps_solid.py" "$case_file" --coupled --out "$out" --threads "$threads"
else
  start solid "$build/solid_dem/solid_dem" "$case_file" --coupled --out "$out" --threads "$threads" "${extra[@]}"
fi
echo "run_coupled: coupler ${pid_of[coupler]}, fluid ${pid_of[fluid]}, solid ${pid_of[solid]}; logs in $out/"
tail -n +1 -F "$out/coupler.out" 2>/dev/null &
tail_pid=$!

status=0
failed=""
remaining=3
while [ $remaining -gt 0 ]; do
  wait -n -p done_pid "${pid_of[@]}"
  rc=$?
  [ -n "${done_pid:-}" ] || continue
  remaining=$((remaining - 1))
  name=${name_of[$done_pid]}
  unset "pid_of[$name]"
  if [ $rc -ne 0 ] && [ -z "$failed" ]; then
    failed=$name; status=$rc
    sleep 2  # let the others report the failure themselves before they are stopped
    stop_all
  fi
done
kill $tail_pid 2>/dev/null; wait $tail_pid 2>/dev/null
wall=$(awk -v a="$t0" -v b="$(date +%s%N)" 'BEGIN{printf "%.1f", (b-a)/1e9}')
if [ -n "$failed" ]; then
  echo "run_coupled: $failed FAILED (exit $status). Last lines of $out/$failed.out:" >&2
  tail -n 15 "$out/$failed.out" >&2
  exit $status
fi
echo "run_coupled: finished in ${wall} s. Results in $out/: fluid.h5/.xmf, solid.h5/.xmf (open the"
echo "  .xmf files in ParaView), coupling.h5 (per-window record), *.out (logs)."
