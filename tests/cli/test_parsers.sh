#!/usr/bin/env bash
# The wvbi command's parsers on hostile input (issue 13, found by tests/fuzz): an input
# error is exit 2 with a message naming the file, never a crash or a hang.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
expect() { # expect CODE NEEDLE -- command...
  local code=$1 needle=$2; shift 3
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -qF -- "$needle" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (want $code), output:"; echo "$out" | tail -5; echo "(wanted: $needle)"; fail=1
  else echo "ok: $*"; fi
}
short() { sed 's/duration_s: 120/duration_s: 40/; s/count: 2/count: 1/' "$src/tests/data/short-deck.yaml"; }

# An empty vehicle file: it crashed wvbi run with SIGSEGV.
: > empty.yaml
short | sed 's/direction: backward}/direction: backward, model: empty.yaml}/' > empty-vehicle.yaml
expect 2 "empty.yaml: empty vehicle file" -- "$wvbi" run empty-vehicle.yaml --records 1 --out out

# 100 000 nested flow sequences (200 kB) took 52 s, quadratic in the depth: now refused at once.
{ printf 'bridge:\n  model: queensferry-like\nwind:\n  mean_speed_ms: '
  printf '%*s' 100000 '' | tr ' ' '['; printf '%*s\n' 100000 '' | tr ' ' ']'; } > nested.yaml
expect 2 "nested.yaml:4:80: nested deeper than 64 levels, the limit of a scenario file" -- timeout 10 "$wvbi" check nested.yaml

# An integer beyond its field's range: libcyaml's "Invalid value" named no line, column or key.
printf 'bridge:\n  model: queensferry-like\nanalysis:\n  seed: 18446744073709551616\n' > seed.yaml
expect 2 "seed.yaml:4:9: analysis.seed: expected a non-negative integer up to 18446744073709551615, found '18446744073709551616'" \
  -- "$wvbi" check seed.yaml

# Files a scenario names: the reason of a missing one (it said "(Success)"), a folder named as such.
mkdir folder.csv
printf 'mode,frequency_hz\n1,0.5\n' > f.csv
printf 'bridge:\n  model: import\n  import:\n    frequencies: missing.csv\n    shapes: folder.csv\n' > files.yaml
expect 2 "files.yaml:4:18: bridge.import.frequencies: expected a readable file, found none at missing.csv (No such file or directory)" \
  -- "$wvbi" check files.yaml
expect 2 "files.yaml:5:13: bridge.import.shapes: expected a readable file, found a folder at folder.csv" -- "$wvbi" check files.yaml

# CSV tables: a byte-order mark skipped, a NUL refused where it is, a folder said to be one (it was exit 1, "cannot read").
{ printf '\xef\xbb\xbft_s,a_z\n'; awk 'BEGIN { for (i = 0; i < 300; i++) printf "%.2f,0.%d\n", i / 100, i % 7 }'; } > bom.csv
expect 0 "a_w = " -- "$wvbi" assess-accel bom.csv --weighting Wk
{ printf 't_s,a_z\n0,0.15\0garbage\n'; for i in $(seq 1 20); do printf '0.%02d,0\n' $i; done; } > nul.csv
expect 2 "nul.csv:2:7: a NUL byte, expected text" -- "$wvbi" assess-accel nul.csv --weighting Wk
mkdir accel.csv
expect 2 "accel.csv: a folder, expected a file" -- "$wvbi" assess-accel accel.csv --weighting Wd

# Modal shapes that cannot be mass-normalised: scaled by 1e300, or a mode with no motion.
"$wvbi" modes "$src/tests/data/short-deck.yaml" --out modes --no-plot > /dev/null
printf 'bridge:\n  model: import\n  import:\n    frequencies: modes/frequencies.csv\n    shapes: big.csv\n' > big.yaml
awk -F, -v OFS=, 'NR == 1 {print; next} {for (i = 2; i <= NF; i++) $i = $i * 1e300; print}' modes/shapes.csv > big.csv
expect 2 "big.csv:3: column 'h_1'" -- "$wvbi" check big.yaml
awk -F, -v OFS=, 'NR > 1 {$2 = $3 = $4 = 0} {print}' modes/shapes.csv > big.csv
expect 2 "big.csv: mode 1 (p_1, h_1, alpha_1) is zero at every node" -- "$wvbi" check big.yaml

[ $fail -eq 0 ] && echo "parsers: ok"
exit $fail
