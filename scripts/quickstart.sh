#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install the dependencies, build, and run the main
# job — the coupled elastic gate (Antoci et al. 2007) at the default (coarse) resolution.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh
./scripts/run_coupled.sh configs/elastic_gate.toml --out runs/elastic_gate
