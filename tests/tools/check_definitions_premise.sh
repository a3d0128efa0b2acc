#!/usr/bin/env bash
# Test premise of Definitions.CheckScript: tools/check_definitions.py must
# find each kind of finding it exists for, in a small tree planted with one
# of each (a scenario key spelled outside scenario_keys.hpp, a `type == "`
# comparison outside the YAML edge, a long file with no reason), and pass
# the same tree once they are gone.
# Usage: check_definitions_premise.sh SOURCE_DIR
set -euo pipefail
src=$1
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/scenarios/outputs" "$tree/plugin/src" "$tree/tests"
cp "$src/scenarios/outputs/scenario_keys.hpp" "$tree/scenarios/outputs/"
key=$(grep -o '"robot\.[a-z_]*"' "$src/scenarios/outputs/scenario_keys.hpp" | head -1)
printf 'const char* k = %s;\nbool f(const std::string& type) { return type == "circle"; }\n' "$key" > "$tree/plugin/src/planted.cpp"
for i in $(seq 1 650); do echo "// line $i"; done > "$tree/tests/long.cpp"

fail() { echo "FAIL: $*"; exit 1; }
set +e
out=$(/usr/bin/python3 "$src/tools/check_definitions.py" "$tree"); rc=$?
set -e
echo "$out"
[ "$rc" -eq 1 ] || fail "expected exit 1 with planted findings, found $rc"
grep -q "plugin/src/planted.cpp:1: the scenario key" <<<"$out" || fail "the planted key literal was not found"
grep -q 'plugin/src/planted.cpp:2: a `type == "..."` comparison' <<<"$out" || fail "the planted type comparison was not found"
grep -q "tests/long.cpp:1: 650 lines" <<<"$out" || fail "the planted long file was not found"
grep -q "3 findings" <<<"$out" || fail "expected exactly 3 findings"

# Fixed: the key named through a constant, the enum compared, a reason given.
printf 'const char* k = keys::robot::mass;\nbool f(TrajectoryType t) { return t == TrajectoryType::Circle; }\n' > "$tree/plugin/src/planted.cpp"
sed -i '1i // Longer than 600 lines: a planted file of the premise test.' "$tree/tests/long.cpp"
out=$(/usr/bin/python3 "$src/tools/check_definitions.py" "$tree") || fail "the fixed tree still has findings: $out"
echo "$out"
grep -q "0 findings" <<<"$out" || fail "expected 0 findings on the fixed tree"
echo "PASS"
