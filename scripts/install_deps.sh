#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and runs with (uses sudo when not root).
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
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
