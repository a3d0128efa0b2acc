#!/usr/bin/env bash
# Fresh Debian 12: install what is missing, build, run the default scenario
# (the paper's 3-cable case with feedforward).
set -euo pipefail
cd "$(dirname "$0")"
source tools/deps.sh
cddr_install_missing
cddr_build
./build/cddr run scenarios/paper/three_cable_feedforward.yaml --out out/three_cable_feedforward
