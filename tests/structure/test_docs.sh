#!/usr/bin/env bash
# Docs that cannot drift from the code (issue 27): docs/scenario.md's keys
# against the schema both ways (check_scenario_keys.py), on the source tree
# and on two copies made to fail: a key the docs lost, a key the schema has
# not.
set -u
src=$(cd "$1" && pwd)
py=/usr/bin/python3
fail=0
$py "$src/tests/structure/check_scenario_keys.py" "$src" || fail=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/scenario" "$tmp/docs"
cp "$src/src/scenario/schema.c" "$tmp/src/scenario/"
grep -v '^| `history_every` |' "$src/docs/scenario.md" > "$tmp/docs/scenario.md"
out=$($py "$src/tests/structure/check_scenario_keys.py" "$tmp" 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "output.history_every: in the schema (src/scenario/schema.c), not in docs/scenario.md" <<< "$out" \
  || { echo "FAIL: a key missing from docs/scenario.md was not found (exit $rc): $out"; fail=1; }
awk '{print} /^\| `mean_speed_ms` \|/ {print "| `gust_factor` | made up | — | 1 |"}' "$src/docs/scenario.md" > "$tmp/docs/scenario.md"
out=$($py "$src/tests/structure/check_scenario_keys.py" "$tmp" 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "wind.gust_factor: in docs/scenario.md, not a key of the schema" <<< "$out" \
  || { echo "FAIL: a key documented but not in the schema was not found (exit $rc): $out"; fail=1; }
[ $fail -eq 0 ] && echo "docs: ok"
exit $fail
