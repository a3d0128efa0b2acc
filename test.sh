#!/usr/bin/env bash
# Build and run the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")"
source tools/deps.sh
cddr_install_missing
cddr_build
ctest --test-dir build --output-on-failure -j"$(nproc)"
