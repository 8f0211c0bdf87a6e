#!/usr/bin/env bash
# Docs that cannot drift from the code (issue 27): docs/scenario.md's keys
# against the schema both ways (check_scenario_keys.py), on the source tree
# and on two copies made to fail: a key the docs lost, a key the schema has
# not; and docs/design.md's list of the source files over 600 lines.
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
# docs/design.md, "Files over 600 lines": exactly the source files over 600 lines
big_files() { # DIR: exit 1 naming each difference
  $py - "$1" << 'PY'
import glob, os, re, sys
src = sys.argv[1]
text = open(os.path.join(src, "docs", "design.md"), encoding="utf-8").read()
m = re.search(r"### Files over 600 lines\n(.*?)\n## ", text, re.S)
listed = set(re.findall(r"^\| `(src/[^`]+)` \|", m.group(1), re.M)) if m else set()
big = set()
for f in glob.glob(os.path.join(src, "src", "*", "*.c")) + glob.glob(os.path.join(src, "src", "*", "*.cpp")):
    with open(f, encoding="utf-8") as h:
        if sum(1 for _ in h) > 600:
            big.add(os.path.relpath(f, src))
for f in sorted(big - listed):
    print("FAIL: %s: over 600 lines, not in docs/design.md's 'Files over 600 lines' with its one job" % f)
for f in sorted(listed - big):
    print("FAIL: %s: in docs/design.md's 'Files over 600 lines', but it has 600 or fewer (or is gone)" % f)
print("files over 600 lines: %d, each listed" % len(big) if big == listed else "")
sys.exit(0 if big == listed else 1)
PY
}
big_files "$src" || fail=1
mkdir -p "$tmp/src/wind" && cp "$src/docs/design.md" "$tmp/docs/" && seq 601 > "$tmp/src/wind/long.c"
out=$(big_files "$tmp" 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "src/wind/long.c: over 600 lines, not in" <<< "$out" && grep -q "src/engine/engine.c: in docs/design.md" <<< "$out" \
  || { echo "FAIL: the list of files over 600 lines was not checked (exit $rc): $out"; fail=1; }
[ $fail -eq 0 ] && echo "docs: ok"
exit $fail
