#!/usr/bin/env bash
# Reruns one side of a recorded coupled run alone: the coupler replays the record (made with
# [coupling] record_messages = true) for the coupler and the other side.
#
#   scripts/replay.sh RECORD.h5 --for solid|fluid CASE.toml [--out DIR] [--threads N]
#       [--build DIR] [--debug [--debugger "gdb --args"]] [--warn-only] [--tolerance REL]
#
# DIR defaults to <record's directory>/replay_<side>; the side writes its output there (the
# original run is left alone). Give CASE the case file of the recorded run (its copy
# <run>/case.toml) and the same --threads for a bitwise comparison. With --debug the side runs
# under the debugger in the foreground, and the coupler's deadlines are $SPHDEM_DEBUG_TIMEOUT
# (default 86400 s). Prints the coupler's verdict; exits non-zero on a difference or failure.
set -uo pipefail

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }
[ $# -ge 1 ] || usage
case $1 in -h|--help) usage 0 ;; esac
record=$1; shift
side=""; case_file=""; out=""; threads=${OMP_NUM_THREADS:-1}
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build"; debug=0; debugger="gdb --args"; coupler_args=()
while [ $# -gt 0 ]; do
  case $1 in
    --for) side=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --debug) debug=1; shift ;;
    --debugger) debugger=$2; shift 2 ;;
    --warn-only) coupler_args+=(--warn-only); shift ;;
    --tolerance) coupler_args+=(--tolerance "$2"); shift 2 ;;
    -h|--help) usage 0 ;;
    -*) echo "replay: unknown option '$1'" >&2; usage ;;
    *) [ -z "$case_file" ] || { echo "replay: one case file only" >&2; usage; }; case_file=$1; shift ;;
  esac
done
[ -f "$record" ] || { echo "replay: record '$record' not found" >&2; exit 2; }
case $side in solid|fluid) ;; *) echo "replay: --for solid or --for fluid is required" >&2; exit 2 ;; esac
[ -n "$case_file" ] && [ -f "$case_file" ] || { echo "replay: case file '${case_file}' not found" >&2; exit 2; }
program=$([ "$side" = solid ] && echo solid_dem/solid_dem || echo fluid_sph/fluid_sph)
for p in coupler/coupler "$program"; do
  [ -x "$build/$p" ] || { echo "replay: $build/$p not built (run scripts/build.sh)" >&2; exit 2; }
done
[ -n "$out" ] || out="$(dirname "$record")/replay_$side"
mkdir -p "$out" || { echo "replay: cannot create '$out'" >&2; exit 2; }
rm -f "$out/coupler.ipc"
if [ $debug -eq 1 ]; then
  t=${SPHDEM_DEBUG_TIMEOUT:-86400}
  coupler_args+=(--timeout "$t" --connect-timeout "$t")
fi

"$build/coupler/coupler" "$case_file" --replay "$record" --for "$side" --out "$out" \
  "${coupler_args[@]}" >"$out/coupler.out" 2>&1 </dev/null &
coupler_pid=$!
trap 'kill $coupler_pid 2>/dev/null; exit 130' TERM
cmd=("$build/$program" "$case_file" --coupled --out "$out" --threads "$threads")
if [ $debug -eq 1 ]; then
  eval "dbg=($debugger)"  # the user's words, quotes honoured
  echo "replay: the $side under: $debugger ${cmd[*]}"
  trap ':' INT  # Ctrl-C belongs to the debugger
  "${dbg[@]}" "${cmd[@]}"
  side_rc=0
  trap - INT
else
  "${cmd[@]}" >"$out/$side.out" 2>&1 </dev/null
  side_rc=$?
fi
# The coupler ends on the side's Goodbye, or names it when it fails or goes silent.
for _ in $(seq 20); do kill -0 $coupler_pid 2>/dev/null || break; sleep 0.5; done
kill $coupler_pid 2>/dev/null
wait $coupler_pid
coupler_rc=$?
verdict=$(grep -m1 '^replay: ' "$out/coupler.out")
if [ -n "$verdict" ]; then echo "$verdict"; else tail -n 5 "$out/coupler.out" >&2; fi
if [ $side_rc -ne 0 ]; then
  echo "replay: the $side FAILED (exit $side_rc). Last lines of $out/$side.out:" >&2
  tail -n 15 "$out/$side.out" >&2
  exit $side_rc
fi
exit $coupler_rc
