#!/usr/bin/env bash
# Build the project with AddressSanitizer + UndefinedBehaviorSanitizer (gcc)
# in build-asan/ and run the whole ctest suite under them.
#
#   tools/sanitize.sh            # configure, build, test
#   CDDR_ASAN_DIR=dir tools/sanitize.sh
#
# Only the project's code is instrumented; Debian's Simbody, Ipopt, yaml-cpp
# and Mesa libraries are not, so errors inside them are not seen (but their
# calls into our code, and our use of their results, are).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
dir=${CDDR_ASAN_DIR:-build-asan}
jobs=${CDDR_JOBS:-$(nproc)}

flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# -g1: line tables and function names, all that the sanitizers' stack traces
# print; full -g (local variables, types) made the build slower for nothing
# they show (a fresh clone's sanitizer build: 714 s with -g, 497 s with -g1).
start=$(date +%s)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCDDR_BUILD_BENCHMARKS=OFF -DCDDR_TCMALLOC=OFF >/dev/null
cmake --build "$dir" -j"$jobs"
built=$(date +%s)

# Errors abort the test that hit them (halt_on_error), with a stack trace.
# Leak checking stays on; tools/sanitize.supp lists the third-party leaks
# that are not ours (each one justified there).
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$src/tools/sanitize.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$src/tools/ubsan.supp}"
# The random-case allocator tests draw 5 % of their cases (same seeds):
# their projected-gradient reference is ~50x slower under ASan.
export CDDR_TEST_CASES_SCALE="${CDDR_TEST_CASES_SCALE:-0.05}"
# One more test than jobs: the Slurm time-limit test mostly waits (test.sh).
ctest --test-dir "$dir" --output-on-failure -j"$((jobs + 1))" --timeout 600
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
