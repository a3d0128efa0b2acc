#!/usr/bin/env bash
# Build and run the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")"
source tools/deps.sh
cddr_install_missing
cddr_build
# One more test at a time than cores: the Slurm time-limit test (started
# first, tests/slurm/CMakeLists.txt) spends its ~90 s waiting.
ctest --test-dir build --output-on-failure -j"$(( $(nproc) + 1 ))"
