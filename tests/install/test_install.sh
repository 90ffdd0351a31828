#!/usr/bin/env bash
# The installed tree as another code sees it: `cmake --install` into a fresh prefix, the
# programs there answer --version, a small participant (consumer/) is configured with
# find_package(sphdem_coupling) against that prefix alone, built, and coupled as both sides
# through the installed coupler for 20 windows; each side checks what crossed the interface.
#   tests/install/test_install.sh BUILD_DIR [SANITIZE_LIST]
set -euo pipefail
case "${1:-}" in ""|-h|--help)
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit "$([ -n "${1:-}" ] && echo 0 || echo 2)" ;; esac
build=$(realpath "$1")
sanitize=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d /tmp/sphdem_install.XXXXXX)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$tmp"; }
trap cleanup EXIT
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log"
for f in bin/coupler bin/fluid_sph bin/solid_dem include/sphdem_coupling/Participant.hpp \
         include/sphdem_coupling/coupling.pb.h lib/cmake/sphdem_coupling/sphdem_couplingConfig.cmake \
         share/sphdem_coupling/proto/coupling.proto share/doc/sphdem_fsi/LICENSE; do
  [ -e "$prefix/$f" ] || { echo "test_install: $prefix/$f was not installed" >&2; exit 1; }
done
for p in coupler fluid_sph solid_dem; do
  "$prefix/bin/$p" --version | grep -Eq "^$p [0-9]+\.[0-9]+\.[0-9]+" \
    || { echo "test_install: installed $p --version is wrong" >&2; exit 1; }
done

flags=()
if [ -n "$sanitize" ]; then  # the installed library was built with sanitizers: so must this be
  flags=(-DCMAKE_CXX_FLAGS="-fsanitize=$sanitize" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$sanitize")
fi
cmake -S "$here/consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" "${flags[@]}" >"$tmp/configure.log" \
  || { cat "$tmp/configure.log" >&2; exit 1; }
cmake --build "$tmp/consumer" >"$tmp/build.log" || { cat "$tmp/build.log" >&2; exit 1; }

cat >"$tmp/toy.toml" <<'TOML'
[case]
name = "toy"
end_time = 0.002

[coupling]
window = 1.0e-4
timeout = 20.0
TOML
run=$tmp/run
mkdir -p "$run"
"$prefix/bin/coupler" "$tmp/toy.toml" --out "$run" >"$tmp/coupler.out" 2>&1 & pids+=($!)
endpoint="ipc://$run/coupler.ipc"
"$tmp/consumer/toy_participant" solid "$endpoint" "$tmp/toy.toml" >"$tmp/solid.out" 2>&1 & pids+=($!)
"$tmp/consumer/toy_participant" fluid "$endpoint" "$tmp/toy.toml" >"$tmp/fluid.out" 2>&1 & pids+=($!)
status=0
for i in 0 1 2; do
  wait "${pids[$i]}" || { status=$?; echo "test_install: process $i (coupler, solid, fluid) exited $status" >&2; }
done
pids=()
for n in coupler solid fluid; do echo "--- $n"; tail -3 "$tmp/$n.out"; done
[ $status -eq 0 ] || exit 1
grep -q "toy_solid: 20 windows" "$tmp/solid.out" && grep -q "toy_fluid: 20 windows" "$tmp/fluid.out" \
  || { echo "test_install: the toy participants did not run 20 windows" >&2; exit 1; }
echo "test_install: installed into $prefix, consumer built with find_package(sphdem_coupling), 20 windows coupled"
