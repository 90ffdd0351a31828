#!/usr/bin/env bash
# Launches a coupled run: the coupler, fluid_sph and solid_dem on one case file.
#
#   scripts/run_coupled.sh CASE.toml [--out DIR] [--threads N] [--build DIR] [--restart]
#       [--cpu auto|none|K] [--debug solid|fluid [--debugger "gdb --args"]]
#       [--manual solid|fluid] [--check] [-- extra args]
#
# Each program writes its log to DIR/<program>.log and its terminal output to DIR/<name>.out
# (coupler.out, fluid.out, solid.out; DIR defaults to runs/<case file name>). The
# coupler's progress is shown while it runs. If any of the three exits non-zero the others
# stop by themselves (each names the dead or failed peer in its log; they are killed only if
# still running $SPHDEM_STOP_GRACE s later, default 10), the failing one is named with the tail
# of its log, and the script exits non-zero. DIR/pids lists the three process ids.
# [coupling] fluid_program and solid_program pick the sides: fluid_sph, solid_dem, lammps, or
# any command line (another code), with {case}, {out}, {threads} and {endpoint} replaced; such a
# side runs with the case's deadlines, like ours.
# --check checks the whole case (each program's sections, the run directory, the endpoint, the
# programs named) and estimates memory and run time; it starts and writes nothing.
# --restart continues the run in DIR from its latest checkpoint ([coupling] checkpoint_interval);
# the frames and records written after that checkpoint are replaced.
# --debug SIDE runs that side under the debugger in the foreground, the others in the
# background; --manual SIDE starts the others and prints the command to start SIDE by hand.
# Both run on DIR/case_debug.toml, the case with [coupling] timeout and connect_timeout set to
# $SPHDEM_DEBUG_TIMEOUT (default 86400 s), so a side stopped at a breakpoint is not taken for dead.
# --cpu: with one thread (the default) and a serial scheme ([coupling] scheme serial_*) the
# three processes share one CPU (taskset): the serial scheme runs one side at a time, and a
# message to a process asleep on another CPU costs a cross-CPU wake-up at every hop (elastic
# gate, 2-core VM: 27 % of the wall time saved). auto (default) takes the least busy CPU of
# those allowed, K that CPU, none no pinning (always none with --threads > 1). A parallel
# scheme (parallel_*) runs both sides at once, so they never share a CPU: auto puts the fluid on
# the least busy CPU and the solid and the coupler on the next, K,L puts the fluid on K and the
# others on L (a single K is refused); with one CPU allowed nothing is pinned.
# Exit status: 0 success; otherwise that of the program that failed first (README, "Exit
# codes": 1 run-time failure, 2 input error, 3 peer failure), 2 for a wrong command line.
set -uo pipefail
invocation="$0 $*"

# The header above, up to its first line that is not a comment.
usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit "${1:-2}"; }
[ $# -ge 1 ] || usage
case $1 in -h|--help) usage 0 ;; esac
case_file=$1; shift
[ -f "$case_file" ] || { echo "run_coupled: case file '$case_file' not found" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
out="runs/$(basename "${case_file%.toml}")"
build="$root/build"
threads=${OMP_NUM_THREADS:-1}
extra=()
debug_side=""
manual_side=""
restart=()
check=0
cpu=auto
debugger="gdb --args"
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --debug) debug_side=$2; shift 2 ;;
    --manual) manual_side=$2; shift 2 ;;
    --debugger) debugger=$2; shift 2 ;;
    --restart) restart=(--restart); shift ;;
    --cpu) cpu=$2; shift 2 ;;
    --check) check=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage 0 ;;
    *) echo "run_coupled: unknown option '$1'" >&2; usage ;;
  esac
done
for s in "$debug_side" "$manual_side"; do
  case $s in ""|solid|fluid) ;; *) echo "run_coupled: --debug/--manual take 'solid' or 'fluid', not '$s'" >&2; exit 2 ;; esac
done
[ -z "$debug_side" ] || [ -z "$manual_side" ] || { echo "run_coupled: --debug and --manual exclude each other" >&2; exit 2; }
# [coupling] fluid_program / solid_program: fluid_sph, solid_dem, lammps (the LAMMPS solid
# through the Python participant), or any command line, {case} {out} {threads} {endpoint}
# replaced. program_words KEY DEFAULT CASE prints its words, NUL-separated; a bad value exits 2.
program_words() {
  /usr/bin/python3 - "$3" "$1" "$2" "$out" "$threads" <<'PY'
import os, shlex, sys, tomllib
path, key, default, out, threads = sys.argv[1:]
try:
    with open(path, "rb") as f:
        coupling = tomllib.load(f).get("coupling", {})
except (OSError, tomllib.TOMLDecodeError) as e:
    sys.exit(f"run_coupled: cannot read [coupling] of '{path}': {e}")
value = coupling.get(key, default)
try:
    words = shlex.split(value) if isinstance(value, str) else []
except ValueError as e:
    sys.exit(f"run_coupled: {path}: [coupling] {key} = {value!r}: {e}")
if not words:
    sys.exit(f"run_coupled: {path}: [coupling] {key} = {value!r}: give a program name or a "
             "command line")
ep = coupling.get("endpoint", "ipc")
endpoint = "ipc://" + os.path.abspath(os.path.join(out, "coupler.ipc")) if ep == "ipc" else ep
for k, v in {"{case}": path, "{out}": out, "{threads}": threads, "{endpoint}": endpoint}.items():
    words = [w.replace(k, v) for w in words]
sys.stdout.write("\0".join(words))
PY
}
words_file=$(mktemp) || exit 2
read_program() {  # read_program ARRAY KEY DEFAULT: the words into ARRAY, or exit 2
  program_words "$2" "$3" "$case_file" >"$words_file" || { rm -f "$words_file"; exit 2; }
  mapfile -d '' -t "$1" <"$words_file"
}
read_program fluid_words fluid_program fluid_sph
read_program solid_words solid_program solid_dem
# [coupling] scheme: whether the two sides compute at once (parallel_*) or in turn.
scheme=$(/usr/bin/python3 -c 'import sys, tomllib
print(tomllib.load(open(sys.argv[1], "rb")).get("coupling", {}).get("scheme", "serial_explicit"))' "$case_file") &&
  [ -n "${scheme:-}" ] || { echo "run_coupled: cannot read [coupling] of '$case_file'" >&2; exit 2; }
case $scheme in parallel_*) parallel=1 ;; *) parallel=0 ;; esac
for p in coupler/coupler fluid_sph/fluid_sph solid_dem/solid_dem; do
  [ -x "$build/$p" ] || { echo "run_coupled: $build/$p not built (run scripts/build.sh)" >&2; exit 2; }
done
if [ $check -eq 1 ]; then
  # Each program checks its own sections (all three schemas), the run directory and the
  # endpoint, and estimates its share; nothing is started, nothing written.
  rm -f "$words_file"
  status=0
  report=()
  check_one() {  # check_one NAME COMMAND...: its answer, or its error and exit status
    local name=$1 answer rc err
    shift
    err=$(mktemp)
    answer=$("$@" --check 2>"$err"); rc=$?
    if [ $rc -ne 0 ]; then
      echo "run_coupled: the $name check failed (exit $rc):" >&2
      grep -v '^\s*$' "$err" | tail -3 >&2
      [ $status -ne 0 ] || status=$rc
    else
      printf '%s\n' "$answer" | grep -v '^check:'
      report+=("$(printf '%s\n' "$answer" | grep '^check:')")
    fi
    rm -f "$err"
  }
  check_one coupler "$build/coupler/coupler" "$case_file" --out "$out"
  if [ "${fluid_words[*]}" = fluid_sph ]; then
    check_one fluid "$build/fluid_sph/fluid_sph" "$case_file" --coupled --out "$out"
  elif ! command -v "${fluid_words[0]}" >/dev/null; then
    echo "run_coupled: [coupling] fluid_program: '${fluid_words[0]}' is not a program on PATH" >&2; status=2
  else
    echo "fluid: ${fluid_words[*]} (another code: not checked beyond finding it)"
  fi
  if [ "${solid_words[*]}" = solid_dem ]; then
    check_one solid "$build/solid_dem/solid_dem" "$case_file" --coupled --out "$out"
  elif [ "${solid_words[*]}" = lammps ]; then
    echo "solid: LAMMPS (solid_lammps/lammps_solid.py; its [solid] is checked when it starts)"
  elif ! command -v "${solid_words[0]}" >/dev/null; then
    echo "run_coupled: [coupling] solid_program: '${solid_words[0]}' is not a program on PATH" >&2; status=2
  else
    echo "solid: ${solid_words[*]} (another code: not checked beyond finding it)"
  fi
  if [ $status -eq 0 ]; then
    # Serial explicit: one side at a time, so the run takes the sum of both sides' compute.
    printf '%s\n' "${report[@]}" | awk '{ for (i = 2; i <= NF; ++i) { split($i, kv, "=");
        if (kv[1] == "memory_mb") mb += kv[2]; if (kv[1] == "time_s") s += kv[2] } }
      END { printf "run_coupled: the case is valid; estimate %.0f MB, %.0f s of compute on one " \
            "thread a side, plus the coupling (nothing was started or written)\n", mb, s }'
  fi
  exit $status
fi
mkdir -p "$out" || { echo "run_coupled: cannot create run directory '$out'" >&2; exit 2; }
# One stack per run directory: a second one would delete the first one's coupler.ipc and write
# into its HDF5 files. flock on DIR/.lock.stack, held on fd 9 by this script and the three
# programs it starts (inherited), so the lock lasts while any of them runs, and goes with the
# last (kill -9 too). Each program also locks DIR/.lock.<role> itself (common/config/RunLock).
lock_note() {  # the holder's note on one line: pid P (command, started T)
  awk '/^pid /{p=$2} /^command /{sub(/^command /,""); c=$0} /^started /{t=$2}
       END { if (p == "") print "a process that has not written its name yet";
             else printf "pid %s (%s, started %s)\n", p, c, t }' "$1" 2>/dev/null
}
if ! exec 9<>"$out/.lock.stack"; then
  echo "run_coupled: cannot create the lock file $out/.lock.stack" >&2; exit 2
fi
if ! flock -n 9; then
  echo "run_coupled: $out is in use by another coupled run: $(lock_note "$out/.lock.stack");" \
       "wait for it to finish, stop it, or choose another --out" >&2
  exit 2
fi
printf 'pid %s\ncommand %s\nstarted %s\n' "$$" "$invocation" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" \
  >"$out/.lock.stack"
rm -f "$out/coupler.ipc"
cp "$case_file" "$out/case.toml"
alone=${debug_side:-$manual_side}
if [ -n "$alone" ]; then
  # All three run on a copy whose deadlines are long: a side at a breakpoint sends no heartbeat,
  # and a side started by hand may come long after the others.
  debug_timeout=${SPHDEM_DEBUG_TIMEOUT:-86400}
  /usr/bin/python3 - "$case_file" "$out/case_debug.toml" "$debug_timeout" <<'PY' || { echo "run_coupled: cannot write $out/case_debug.toml" >&2; exit 2; }
import re, sys
src, dst, t = sys.argv[1:]
out, section, done = [], None, False
for line in open(src).read().splitlines():
    m = re.match(r"\s*\[([^\]]*)\]", line)
    if m:
        section = m.group(1).strip()
        out.append(line)
        if section == "coupling":
            out += [f"timeout = {t}", f"connect_timeout = {t}"]
            done = True
        continue
    if section == "coupling" and re.match(r"\s*(timeout|connect_timeout)\s*=", line):
        continue
    out.append(line)
if not done:
    out += ["", "[coupling]", f"timeout = {t}", f"connect_timeout = {t}"]
open(dst, "w").write("\n".join(out) + "\n")
PY
  case_file="$out/case_debug.toml"
fi

# CPUs (see --cpu above): serial schemes, one CPU for the three; parallel schemes, one for the
# fluid and another for the solid and the coupler. auto picks the allowed CPUs that were
# idlest over 0.1 s.
declare -A pin_of=([coupler]="" [fluid]="" [solid]="")
idlest_cpus() {
  /usr/bin/python3 - <<'PY'
import os, time
def idle():
    out = {}
    for line in open("/proc/stat"):
        f = line.split()
        if f[0].startswith("cpu") and f[0] != "cpu":
            out[int(f[0][3:])] = int(f[4]) + int(f[5])  # idle + iowait
    return out
a = idle(); time.sleep(0.1); b = idle()
print(" ".join(map(str, sorted(sorted(os.sched_getaffinity(0)),
                               key=lambda c: a.get(c, 0) - b.get(c, 0)))))
PY
}
case $cpu in
  none) ;;
  auto|[0-9]*)
    if [ "$threads" = 1 ]; then
      if [ "$parallel" = 1 ]; then
        if [ "$cpu" = auto ]; then
          read -r first second _ < <(idlest_cpus) || first=""
        elif [[ $cpu =~ ^([0-9]+),([0-9]+)$ ]] && [ "${BASH_REMATCH[1]}" != "${BASH_REMATCH[2]}" ]; then
          first=${BASH_REMATCH[1]}; second=${BASH_REMATCH[2]}
        else
          echo "run_coupled: [coupling] scheme = $scheme runs the fluid and the solid at once:" \
               "--cpu takes two CPUs K,L (the fluid on K, the solid and the coupler on L), auto" \
               "or none, not '$cpu'" >&2
          exit 2
        fi
        if [ -n "${first:-}" ] && [ -n "${second:-}" ]; then
          pin_of[fluid]=$first; pin_of[solid]=$second; pin_of[coupler]=$second
          cpu="$first,$second"
        fi
      else
        if [ "$cpu" = auto ]; then
          read -r cpu _ < <(idlest_cpus) || cpu=""
        elif ! [[ $cpu =~ ^[0-9]+$ ]]; then
          echo "run_coupled: --cpu takes auto, none or a CPU number, not '$cpu'" >&2; exit 2
        fi
        [ -n "$cpu" ] && pin_of=([coupler]=$cpu [fluid]=$cpu [solid]=$cpu)
      fi
    fi ;;
  *) echo "run_coupled: --cpu takes auto, none, a CPU number or (parallel schemes) K,L, not '$cpu'" >&2; exit 2 ;;
esac

declare -A pid_of name_of
start() {  # start NAME COMMAND...
  local name=$1; shift
  if [ "$name" = "$alone" ]; then
    printf -v cmd '%q ' "$@"
    if [ -n "$manual_side" ]; then
      echo "run_coupled: start the $name yourself (in $PWD), e.g. under a debugger:"
      echo "  ${cmd% }"
    else
      debug_cmd=("$@")
    fi
    return
  fi
  local pin=()
  [ -z "${pin_of[$name]}" ] || pin=(taskset -c "${pin_of[$name]}")
  "${pin[@]}" "$@" >"$out/$name.out" 2>&1 </dev/null &
  pid_of[$name]=$!
  name_of[$!]=$name
}
# Still running: exists and is not a zombie (one that has exited but is not yet reaped).
running() { kill -0 "$1" 2>/dev/null && [ "$(cut -d' ' -f3 "/proc/$1/stat" 2>/dev/null)" != Z ]; }
declare -A signalled  # the ones this script killed (not a cause of the failure)
stop_all() {
  for n in "${!pid_of[@]}"; do running "${pid_of[$n]}" && kill "${pid_of[$n]}" 2>/dev/null && signalled[$n]=1; done
  sleep 1
  for n in "${!pid_of[@]}"; do running "${pid_of[$n]}" && kill -9 "${pid_of[$n]}" 2>/dev/null && signalled[$n]=1; done
}
# A failure seen (name, exit status). The first is named, except that a process killed by a
# signal not of ours is the cause, and the survivor that noticed it first (the coupler sees a
# dead peer within milliseconds) may have been reaped before it.
note_failure() {
  local n=$1 rc=$2
  [ "$rc" -ne 0 ] || return 0
  if [ -z "$failed" ]; then
    failed=$n; status=$rc
    stop_after_grace
  elif [ "$rc" -gt 128 ] && [ "$status" -le 128 ] && [ -z "${signalled[$n]:-}" ]; then
    failed=$n; status=$rc
  elif [ "$status" -eq 3 ] && [ "$rc" -ne 3 ] && [ -z "${signalled[$n]:-}" ]; then
    failed=$n; status=$rc  # exit 3 blames a peer: the peer's own failure is the cause
  fi
}
# A signal to this script (Ctrl-C, kill, a closed terminal) stops the three and the progress
# display; a reader that goes away (| head -1) only silences the display.
on_signal() {
  echo "run_coupled: $1, stopping all" >&2
  stop_all
  [ -z "${tail_pid:-}" ] || kill "$tail_pid" 2>/dev/null
  exit "$2"
}
trap 'on_signal interrupted 130' INT
trap 'on_signal terminated 143' TERM
trap 'on_signal "hung up" 129' HUP
trap 'exec >/dev/null' PIPE
# After a failure the others stop by themselves (deadlines, Stop): give them the time, then
# kill what is left and say so.
stop_after_grace() {
  local grace=${SPHDEM_STOP_GRACE:-10} waited=0
  while [ "$waited" -lt $((grace * 10)) ]; do
    local alive=0
    for n in "${!pid_of[@]}"; do running "${pid_of[$n]}" && alive=1; done
    [ $alive -eq 0 ] && return
    sleep 0.1
    waited=$((waited + 1))
  done
  for n in "${!pid_of[@]}"; do
    running "${pid_of[$n]}" && hung[$n]=1 &&
      echo "run_coupled: the $n did not stop within ${grace} s of the failure; killing it" >&2
  done
  stop_all
}
declare -A hung  # still running after the grace: frozen or hung

t0=$(date +%s%N)
status=0
failed=""
if [ ${#restart[@]} -gt 0 ] && [ ! -f "$out/checkpoints/latest" ]; then
  echo "run_coupled: --restart, but $out/checkpoints/latest does not exist: no checkpoint was" \
       "completed in $out (set [coupling] checkpoint_interval)" >&2
  exit 2
fi
start coupler "$build/coupler/coupler" "$case_file" --out "$out" "${restart[@]}" "${extra[@]}"
# With --debug/--manual, case_file is now the copy with long deadlines: read the programs again.
read_program fluid_words fluid_program fluid_sph
read_program solid_words solid_program solid_dem
rm -f "$words_file"
if [ "${fluid_words[*]}" = fluid_sph ]; then
  start fluid "$build/fluid_sph/fluid_sph" "$case_file" --coupled --out "$out" --threads "$threads" "${extra[@]}"
else  # another code: its own command line, the case's deadlines
  start fluid "${fluid_words[@]}"
fi
if [ "${solid_words[*]}" = lammps ]; then
  start solid env SPHDEM_PROTO_PYTHON="$build/python/generated" /usr/bin/python3 \
    "$root/solid_lammps/lammps_solid.py" "$case_file" --coupled --out "$out" --threads "$threads"
elif [ "${solid_words[*]}" = solid_dem ]; then
  start solid "$build/solid_dem/solid_dem" "$case_file" --coupled --out "$out" --threads "$threads" "${extra[@]}"
else
  start solid "${solid_words[@]}"
fi
for n in coupler fluid solid; do echo "$n=${pid_of[$n]:-}"; done >"$out/pids"
if [ -n "${pin_of[fluid]}" ]; then
  if [ "$parallel" = 1 ]; then
    echo "run_coupled: the fluid on CPU ${pin_of[fluid]}, the solid and the coupler on CPU ${pin_of[solid]} (--cpu none: no pinning)"
  else
    echo "run_coupled: the three share CPU ${pin_of[fluid]} (--cpu none: no pinning)"
  fi
fi
echo "run_coupled: coupler ${pid_of[coupler]}, fluid ${pid_of[fluid]:-(${debug_side:+debugger}${manual_side:+by hand})}, solid ${pid_of[solid]:-(${debug_side:+debugger}${manual_side:+by hand})}; logs in $out/"
if [ -n "$debug_side" ]; then
  eval "dbg=($debugger)"  # the user's words, quotes honoured
  echo "run_coupled: the $debug_side under: $debugger ${debug_cmd[*]}"
  trap ':' INT  # Ctrl-C belongs to the debugger; the others ignore it (background)
  "${dbg[@]}" "${debug_cmd[@]}"
  echo "run_coupled: debugger exited ($?); waiting up to 10 s for the others"
  trap 'on_signal interrupted 130' INT
  for _ in $(seq 20); do
    [ -n "$(jobs -rp)" ] || break
    sleep 0.5
  done
  if [ -n "$(jobs -rp)" ]; then
    echo "run_coupled: the others did not finish; stopping them" >&2
    stop_all
  fi
  # Their statuses (wait -n below does not see processes already reaped).
  for n in "${!pid_of[@]}"; do
    wait "${pid_of[$n]}"
    rc=$?
    if [ $rc -ne 0 ] && [ -z "$failed" ]; then failed=$n; status=$rc; fi
  done
  pid_of=()
fi
# The coupler's progress; --pid: it goes with this script, whatever ends it; 9>&-: it does not
# hold the stack's lock.
tail -n +1 -F --pid=$$ "$out/coupler.out" 2>/dev/null 9>&- &
tail_pid=$!

remaining=${#pid_of[@]}
while [ $remaining -gt 0 ]; do
  done_pid=""
  wait -n -p done_pid "${pid_of[@]}" 2>/dev/null
  rc=$?
  if [ -z "${done_pid:-}" ]; then
    # wait -n does not see processes bash has already reaped (e.g. while stop_all slept), and
    # would loop here for ever: collect what is left one by one.
    for n in "${!pid_of[@]}"; do
      wait "${pid_of[$n]}" 2>/dev/null
      rc=$?
      unset "pid_of[$n]"
      remaining=$((remaining - 1))
      note_failure "$n" "$rc"
    done
    continue
  fi
  remaining=$((remaining - 1))
  name=${name_of[$done_pid]}
  unset "pid_of[$name]"
  note_failure "$name" "$rc"
done
kill $tail_pid 2>/dev/null; wait $tail_pid 2>/dev/null
wall=$(awk -v a="$t0" -v b="$(date +%s%N)" 'BEGIN{printf "%.1f", (b-a)/1e9}')
if [ -n "$failed" ] && [ "$status" -eq 3 ] && [ ${#hung[@]} -gt 0 ]; then
  # The side that exited 3 named a peer dead or hung, and that peer was still running after
  # the grace: frozen (stopped, deadlocked), the cause; the one that noticed is innocent.
  for n in "${!hung[@]}"; do culprit=$n; done
  echo "run_coupled: the $culprit stopped responding: the $failed reported it dead or hung" \
       "(exit 3) and it was still running ${SPHDEM_STOP_GRACE:-10} s later (killed). Last lines" \
       "of $out/$failed.out:" >&2
  tail -n 15 "$out/$failed.out" >&2
  exit 3
fi
if [ -n "$failed" ]; then
  if [ "$status" -gt 128 ]; then
    echo "run_coupled: the $failed was killed by signal $((status - 128)) (exit $status). Last lines of $out/$failed.out:" >&2
  else
    echo "run_coupled: $failed FAILED (exit $status). Last lines of $out/$failed.out:" >&2
  fi
  tail -n 15 "$out/$failed.out" >&2
  exit $status
fi
echo "run_coupled: finished in ${wall} s. Results in $out/: fluid.h5/.xmf, solid.h5/.xmf (open the"
echo "  .xmf files in ParaView), coupling.h5 (per-window record), *.out (logs)."
