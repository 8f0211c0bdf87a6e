#!/usr/bin/env bash
# wvbi pavement: the two wheel lines of a lane, every line, correlation
# options, the plot, and its bad input (exit 2, nothing written).
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
scn="$src/scenarios/queensferry-convoy.yaml"
"$wvbi" pavement "$scn" --record 2 --out "$tmp/p.csv" >/dev/null || { echo "FAIL: pavement run"; fail=1; }
[ "$(head -1 "$tmp/p.csv")" = "x_m,r_leeward_m,r_windward_m" ] || { echo "FAIL: header $(head -1 "$tmp/p.csv")"; fail=1; }
rows=$(($(wc -l < "$tmp/p.csv") - 1))
[ "$rows" -eq 332301 ] || { echo "FAIL: $rows rows, expected 332301 (3323 m at 1 cm)"; fail=1; }
[ -s "$tmp/p.png" ] && [ -s "$tmp/p.gp" ] || { echo "FAIL: no plot"; fail=1; }
"$wvbi" pavement "$scn" --record 2 --correlation full --out "$tmp/f.csv" >/dev/null
awk -F, 'NR>1 && $2 != $3 {bad=1} END {exit bad}' "$tmp/f.csv" || { echo "FAIL: full correlation lines differ"; fail=1; }
# The leeward (reference) line is the same under every option.
cmp <(cut -d, -f2 "$tmp/p.csv") <(cut -d, -f2 "$tmp/f.csv") || { echo "FAIL: leeward line changed with the option"; fail=1; }
"$wvbi" pavement "$scn" --record 2 --lines all --out "$tmp/all.csv" >/dev/null
cols=$(head -1 "$tmp/all.csv" | awk -F, '{print NF}')
[ "$cols" -eq 13 ] || { echo "FAIL: --lines all gave $cols columns, expected x + 12 lines"; fail=1; }
out=$("$wvbi" pavement "$scn" --record 1 --lane 3 --out "$tmp/bad.csv" 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "lane 3 does not exist" <<<"$out" && [ ! -e "$tmp/bad.csv" ]; } || { echo "FAIL: bad lane: $rc $out"; fail=1; }
out=$("$wvbi" pavement "$scn" 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q -- "--record R" <<<"$out"; } || { echo "FAIL: missing record: $rc"; fail=1; }
printf 'bridge:\n  model: queensferry-like\npavement:\n  road: custom\n  gd0_m3: 0\n' > "$tmp/g.yaml"
out=$("$wvbi" pavement "$tmp/g.yaml" --record 1 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "g.yaml:5:11: pavement.gd0_m3: expected a value in (0, 1] m^3 (a physical range), found 0" <<<"$out"; } || { echo "FAIL: gd0 0: $rc $out"; fail=1; }
[ $fail -eq 0 ] && echo "pavement CLI: ok"
exit $fail
