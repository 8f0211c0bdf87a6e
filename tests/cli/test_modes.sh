#!/usr/bin/env bash
# wvbi check and wvbi modes on the default scenario, then the import round
# trip: the written modes re-imported give the same model (same bytes).
set -eu
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$wvbi" check "$src/scenarios/queensferry-convoy.yaml" | tee "$tmp/check.txt"
grep -q "^ok$" "$tmp/check.txt"
# the convoy truck's frequencies on a rigid road, paper Table 1 (1.80 is 1.81 here: Table 1 rounds, docs/model.md)
grep -q "^  vehicle  truck12: 12 modes on a rigid road \[Hz\]: 1.12 1.81 2.86 3.29 3.65 3.76 3.87 4.64 5.05 5.45 11.85 14.51$" "$tmp/check.txt"
"$wvbi" modes "$src/scenarios/queensferry-convoy.yaml" --out "$tmp/a" --no-plot
head -2 "$tmp/a/frequencies.csv" | grep -q "^mode,frequency_hz,damping_ratio,kind$"
head -1 "$tmp/a/shapes.csv" | grep -q "^x_m,p_1,h_1,alpha_1,p_2"
cat > "$tmp/import.yaml" <<YAML
bridge:
  model: import
  import:
    frequencies: a/frequencies.csv
    shapes: a/shapes.csv
YAML
"$wvbi" modes "$tmp/import.yaml" --out "$tmp/b" --no-plot
cmp "$tmp/a/frequencies.csv" "$tmp/b/frequencies.csv"
cmp "$tmp/a/shapes.csv" "$tmp/b/shapes.csv"
echo "round trip: identical"
