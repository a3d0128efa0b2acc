#!/usr/bin/env bash
# Installs the build into a fresh prefix, builds tests/install/consumer
# against it as a separate CMake project (nothing of the source tree on its
# include path) and checks that its run of the paper case equals the
# installed `cddr run` of the same scenario: peak error to 1e-9 m, the same
# slack events; then builds examples/ the same way and checks their numbers
# (check_examples.py). Usage: check_install.sh BUILD_DIR SOURCE_DIR WORK_DIR [CXX_FLAGS [LINKER_FLAGS]]
# (the flags of the build, e.g. the sanitizers of tools/sanitize.sh, which a
# consumer of instrumented static libraries needs as well).
set -euo pipefail
build=$1 src=$2 work=$3 cxxflags=${4:-} ldflags=${5:-}
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/cddr/cddrConfig.cmake"
test -f "$work/prefix/share/cddr/scenarios/paper/three_cable_feedforward.yaml"
# The installed program loads the Simbody it was built against (a Release
# one from CDDR_SIMBODY_PREFIX must not become Debian's, whose State has
# another layout: that crashes rather than fails).
simbody_of() { ldd "$1" | awk '/libSimTKsimbody/ {print $3}'; }
built=$(simbody_of "$build/cddr") installed=$(simbody_of "$work/prefix/bin/cddr")
if [ "$built" != "$installed" ]; then
  echo "check_install.sh: the installed cddr loads Simbody from '$installed', the built one from '$built'" >&2
  exit 1
fi
cp -r "$src/tests/install/consumer" "$work/consumer"
cmake -S "$work/consumer" -B "$work/consumer-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_EXE_LINKER_FLAGS="$ldflags" \
  > "$work/configure.log"
cmake --build "$work/consumer-build" -j2 > "$work/build.log"
"$work/consumer-build/paper_circle" > "$work/consumer.txt"
# The examples, as a project of their own against the prefix.
cp -r "$src/examples" "$work/examples"
cmake -S "$work/examples" -B "$work/examples-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_EXE_LINKER_FLAGS="$ldflags" \
  > "$work/examples-configure.log"
cmake --build "$work/examples-build" -j2 > "$work/examples-build.log"
python3 "$src/tests/install/check_examples.py" "$work/examples-build" "$work/prefix/bin/cddr" \
  "$work/prefix/share/cddr/scenarios" "$work"
# The installed program, from the prefix, on the installed scenario.
"$work/prefix/bin/cddr" run "$work/prefix/share/cddr/scenarios/paper/three_cable_feedforward.yaml" \
  --set allocator.method=exact --no-render --quiet --out "$work/run" > /dev/null
python3 - "$work/consumer.txt" "$work/run/summary.json" <<'PY'
import json, sys
got = dict(line.split() for line in open(sys.argv[1]))
summary = json.load(open(sys.argv[2]))
tol = 1e-9  # m: both runs are the same model and allocator; round-off only
peak, expected = float(got["peak_error_m"]), summary["peak_error_m"]
print(f"consumer peak {peak:.12g} m, cddr run {expected:.12g} m, tolerance {tol} m")
print(f"consumer slack events {got['slack_events']}, cddr run {summary['slack_events']}")
ok = abs(peak - expected) <= tol and int(got["slack_events"]) == summary["slack_events"]
sys.exit(0 if ok else 1)
PY
