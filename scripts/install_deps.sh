#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and runs with (uses sudo when not root).
#   scripts/install_deps.sh                  what the build, the tests and the scripts need
#   scripts/install_deps.sh --with-paraview  also ParaView 5.11 (pvbatch, pvpython) and Xvfb, for
#                                            scripts/render.py and the ParaView test (optional:
#                                            the project builds and tests without them)
set -euo pipefail
WITH_PARAVIEW=0
for arg in "$@"; do
  case "$arg" in
    --with-paraview) WITH_PARAVIEW=1 ;;
    -h|--help)  # the header above is the usage
      awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) echo "install_deps.sh: unknown option '$arg' (see --help)" >&2; exit 2 ;;
  esac
done
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config \
  libeigen3-dev libzmq3-dev cppzmq-dev protobuf-compiler libprotobuf-dev \
  libhdf5-dev libgtest-dev libgmock-dev libtomlplusplus-dev libcli11-dev libspdlog-dev libfmt-dev \
  python3 python3-numpy python3-h5py python3-matplotlib python3-zmq python3-protobuf \
  python3-venv python3-pip python3-setuptools python3-wheel \
  lammps python3-lammps \
  clang libclang-rt-14-dev libomp-14-dev  # scripts/fuzz.sh: libFuzzer, sanitizers, OpenMP for clang
if [ "$WITH_PARAVIEW" = 1 ]; then
  # ParaView renders through X on Debian: xvfb-run gives it a display on a headless machine.
  # python3-paraview (paraview.simple) and the MPI runtime pvbatch starts with are only
  # recommended by the paraview package, so they are named here.
  $SUDO apt-get install -y -qq --no-install-recommends paraview python3-paraview \
    mpi-default-bin xvfb xauth
fi
