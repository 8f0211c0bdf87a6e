#!/usr/bin/env bash
# wvbi wind: the long-format record at requested points, its plot, and bad
# input (exit 2, nothing written).
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
scn="$src/tests/data/short-deck.yaml"
"$wvbi" wind "$scn" --record 1 --wind-speed 12.5 --points 0,150,333 --out "$tmp/w.csv" >/dev/null 2>&1 || { echo "FAIL: wind run"; fail=1; }
[ "$(head -1 "$tmp/w.csv")" = "t_s,x_m,u_ms,v_ms,w_ms" ] || { echo "FAIL: header"; fail=1; }
rows=$(($(wc -l < "$tmp/w.csv") - 1))
[ "$rows" -eq $((12000 * 3)) ] || { echo "FAIL: $rows rows, expected 12000 steps x 3 points"; fail=1; }
awk -F, 'NR>1 && $2==150 {s+=$3; n++} END {m=s/n; if (m < 12.25 || m > 12.75) {print "FAIL: mean u " m; exit 1}}' "$tmp/w.csv" || fail=1
[ -s "$tmp/w.png" ] || { echo "FAIL: no plot"; fail=1; }
"$wvbi" wind "$scn" --record 1 --wind-speed 12.5 --points 0,150,333 --out "$tmp/w2.csv" >/dev/null 2>&1
cmp -s "$tmp/w.csv" "$tmp/w2.csv" || { echo "FAIL: same record, different bytes"; fail=1; }
"$wvbi" wind "$scn" --record 1 --wind-speed 0 --points 10 --out "$tmp/still.csv" >/dev/null 2>&1
awk -F, 'NR>1 && ($3 != 0 || $4 != 0 || $5 != 0) {bad=1} END {exit bad}' "$tmp/still.csv" || { echo "FAIL: U = 0 is not still air"; fail=1; }
out=$("$wvbi" wind "$scn" --record 1 --wind-speed -3 --out "$tmp/bad.csv" 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -qF "expected a wind speed in [0, 100] m/s" <<<"$out" && [ ! -e "$tmp/bad.csv" ]; } || { echo "FAIL: U < 0: $rc $out"; fail=1; }
out=$("$wvbi" wind "$scn" --record 1 --points 0,9999 --out "$tmp/bad.csv" 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "outside the road" <<<"$out"; } || { echo "FAIL: point off the road: $rc $out"; fail=1; }
sed 's/duration_s: 120/duration_s: 3/' "$scn" > "$tmp/short.yaml"
out=$("$wvbi" wind "$tmp/short.yaml" --record 1 --out "$tmp/bad.csv" 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "wind.duration_s: expected a value in \[10, 86400\] s (a physical range), found 3" <<<"$out"; } || { echo "FAIL: short duration: $rc $out"; fail=1; }
sed 's/duration_s: 120/duration_s: 120\n  length_v_m: 0/' "$scn" > "$tmp/l0.yaml"
out=$("$wvbi" wind "$tmp/l0.yaml" --record 1 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "wind.length_v_m: expected a value in \[1, 1000\] m (a physical range), found 0" <<<"$out"; } || { echo "FAIL: L = 0: $rc $out"; fail=1; }
[ $fail -eq 0 ] && echo "wind CLI: ok"
exit $fail
