#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install the dependencies, build, and run the main
# job — the coupled elastic gate (Antoci et al. 2007) at the default (coarse) resolution.
set -euo pipefail
case "${1:-}" in -h|--help)  # the header above is the usage
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh
./scripts/run_coupled.sh configs/elastic_gate.toml --out runs/elastic_gate
