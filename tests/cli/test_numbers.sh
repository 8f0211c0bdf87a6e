#!/usr/bin/env bash
# Numbers and messages (issue 26, item 6): numbers are decimal wherever wvbi
# reads one, sizes print readably, a message keeps its reason after a long
# path, a replay vehicle keeps its type, replay rows lie in physical ranges,
# close wind speeds are plotted. The host's locale and a NUL in a Python path
# are tested in python/tests/test_wvbi.py.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
. "$src/tests/cli/expect.sh"
S="$src/tests/data/short-deck.yaml"
sw=(--speeds-kmh 80 --records 1)
truck() { sed "s|^aero: .*|aero: $src/data/vehicle_aero/high-sided-lorry.csv|" "$src/data/vehicles/truck12.yaml"; }
# a replay of one truck on the short deck, 20 m/s, one row a second
sed 's|^traffic:|traffic:\n  kind: replay\n  replay: rec.csv\nvehicles:\n  - {match: truck, model: truck12}\nconvoy_was:|' "$S" \
  | sed '/^convoy_was:/,/^  convoy:/d' > replay.yaml
rows() { echo "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m"
  for k in 0 1 2 3 4 5; do echo "$k,t1,truck,truck,1,0,$((20 * k - 40)),0,20,13.45,0"; done; }
rows > rec.csv
expect 0 "ok" -- "$wvbi" check replay.yaml

# 1. numbers are decimal only (C's strtod read 0x10 as 16, 0x1p4 as 16, and inf, nan)
# the command line
expect 2 "--max-memory: expected a size in bytes, or with K, M or G (e.g. 2G), found '0x10'" -- "$wvbi" run "$S" --records 1 --max-memory 0x10 --out c1
expect 2 "--max-memory: expected a size in bytes, or with K, M or G (e.g. 2G), found '0x1p30'" -- "$wvbi" run "$S" --records 1 --max-memory 0x1p30 --out c1
for u in 0x10 0x1p4 0:0x14:5 10,0x14 10,inf nan; do
  expect 2 "--wind-speeds: expected U or A:B:STEP or U1,U2,... in m/s (0 <= U <= 100), found '$u'" -- "$wvbi" sweep "$S" --wind-speeds "$u" "${sw[@]}" --out c1
done
expect 2 "--speeds-kmh: expected V or A:B:STEP in km/h (0 < V <= 300), found '0x50'" -- "$wvbi" sweep "$S" --wind-speeds 10 --speeds-kmh 0x50 --records 1 --out c1
expect 2 "--wind-speed: expected a decimal number, found '0x10'" -- "$wvbi" wind "$S" --record 1 --wind-speed 0x10 --out c1/w.csv
awk 'BEGIN {print "t_s,az_ms2"; for (i = 0; i < 3000; i++) {t = i * 0.01; printf "%.2f,%.9f\n", t, 1.3 * sin(2 * 3.14159265358979 * 2.385 * t)}}' > a.csv
expect 2 "--dt: expected a decimal number, found '0x1p-7'" -- "$wvbi" assess-accel a.csv --weighting Wk --dt 0x1p-7
[ ! -e c1 ] || { echo "FAIL: a refused number wrote output"; fail=1; }
# YAML: scenario and vehicle files (libcyaml's strtod reads them too)
yaml() { # MESSAGE SED-EXPRESSION
  sed "$2" "$S" > y.yaml
  expect 2 "y.yaml:$1" -- "$wvbi" check y.yaml
}
for v in 0x10 0x1p4 .inf -.inf .nan inf 1e999 1e-400 1_5; do
  yaml "25:18: wind.mean_speed_ms: expected a decimal number, found '$v'" "s/mean_speed_ms: 15/mean_speed_ms: $v/"
done
yaml "16:39: bridge.fe.supports[1].lateral: expected fixed, free or a spring stiffness > 0, found '0x1p30'" 's/P1, x_m: 150, lateral: fixed/P1, x_m: 150, lateral: 0x1p30/'
mkdir -p v && truck | sed 's/^body_mass_kg: .*/body_mass_kg: 0x1p12/' > v/hex.yaml
sed "s|direction: backward}|direction: backward, model: v/hex.yaml}|" "$S" > vhex.yaml
expect 2 "traffic.convoy.model: v/hex.yaml:9:15: body_mass_kg: expected a decimal number, found '0x1p12'" -- "$wvbi" check vhex.yaml
# CSV: a replay, a vehicle's aerodynamic table, pedestrian curves, a measured record
rows | sed '2s/,-40,/,0x10,/' > rec.csv
expect 2 "rec.csv:2: column 'x_m': expected a decimal number, found '0x10'" -- "$wvbi" check replay.yaml
awk -F, 'NR == 3 {$2 = "0x1p-1"} {print}' OFS=, "$src/data/vehicle_aero/high-sided-lorry.csv" > aero.csv
truck | sed "s|^aero: .*|aero: $tmp/aero.csv|" > v/aero.yaml
sed "s|direction: backward}|direction: backward, model: v/aero.yaml}|" "$S" > vaero.yaml
expect 2 "aero.csv:3: column 'C_D': expected a decimal number, found '0x1p-1'" -- "$wvbi" check vaero.yaml
sed '3s/,0.01,/,0x1p-7,/' "$src/data/comfort/iso10137-base.csv" > ped.csv
{ cat "$S"; printf '\nassessment:\n  pedestrian_curves: ped.csv\n'; } > ped.yaml
expect 2 "ped.csv:3: column 'vertical_ms2': expected a decimal number, found '0x1p-7'" -- "$wvbi" run ped.yaml --records 1 --out c1b
awk -F, 'NR == 40 {$2 = "0x1p-3"} {print}' OFS=, a.csv > ahex.csv
expect 2 "ahex.csv:40: column 'az_ms2': expected a decimal number, found '0x1p-3'" -- "$wvbi" assess-accel ahex.csv --weighting Wk
# what is decimal is still read: signs, a leading or trailing point, exponents
rows | sed '2s/,-40,0,20,13.45,0$/,-4e1,+0,2.0E+01,13.45,-.0/; 3s/,20,13.45,0$/,20.,1345e-2,0/' > rec.csv
expect 0 "ok" -- "$wvbi" check replay.yaml

# 2. sizes print in a unit that keeps them readable (1 byte was "0 MB")
expect 2 "exceed the 1 B of --max-memory" -- "$wvbi" run "$S" --records 1 --max-memory 1 --out c2
expect 2 "exceed the 1.5 kB of --max-memory" -- "$wvbi" run "$S" --records 1 --max-memory 1500 --out c2
expect 2 "exceed the 2.5 MB of --max-memory" -- "$wvbi" run "$S" --records 1 --max-memory 2.5M --out c2
out=$("$wvbi" run "$S" --records 1 --max-memory 1 --out c2 2>&1)
grep -q " 0 MB" <<< "$out" && { echo "FAIL: a size printed as 0 MB: $out"; fail=1; }
[ ! -e c2/cases.csv ] || { echo "FAIL: a refused run wrote results"; fail=1; }

# 3. a message keeps its reason: a word of more than 512 bytes (a path and what sticks to it, "PATH:3:18:") is
# shown as its first and last 200 around "..."
shown() { echo "${1:0:200}...${1: -200}"; }
long=$(printf 'a/../%.0s' {1..1000})y.yaml  # 5006 bytes, beyond PATH_MAX
out=$("$wvbi" check "$long" 2>&1)
[ ${#out} -lt 600 ] && grep -qF "wvbi check: $(shown "$long:") cannot open: File name too long" <<< "$out" \
  || { echo "FAIL: a path beyond PATH_MAX: ${#out} bytes, ...${out: -120}"; fail=1; }
deep="$tmp/$(printf 'a-folder-name-of-forty-characters-long-%02d/' {1..14})"  # 600 bytes
mkdir -p "$deep/v" && sed 's/mean_speed_ms: 15/mean_speed_ms: 1e9/' "$S" > "$deep/s.yaml"
expect 2 "$(shown "$deep/s.yaml:25:18:") wind.mean_speed_ms: expected a value in [0, 100] m/s (a physical range), found 1e+09" -- "$wvbi" check "$deep/s.yaml"
truck | sed 's/^body_mass_kg: .*/body_mass_kg: 1e300/' > "$deep/v/t.yaml"
sed "s|direction: backward}|direction: backward, model: $deep/v/t.yaml}|" "$S" > lv.yaml
expect 2 "lv.yaml:31:89: traffic.convoy.model: $(shown "$deep/v/t.yaml:9:15:") body_mass_kg: expected a value in [10, 100000] (a physical range), found 1e+300" -- "$wvbi" check lv.yaml
rows | sed '4s/,13.45,/,0,/' > "$deep/rec.csv"
sed "s|replay: rec.csv|replay: $deep/rec.csv|" replay.yaml > lr.yaml
expect 2 "$(shown "$deep/rec.csv:4:") length_m: expected a vehicle length in [0.1, 60] m, found 0" -- "$wvbi" check lr.yaml
# a word of 512 bytes is shown whole
mid="$tmp/$(head -c 240 /dev/zero | tr '\0' b)/$(head -c $((496 - ${#tmp} - 240)) /dev/zero | tr '\0' c)"
mkdir -p "$mid" && cp "$deep/s.yaml" "$mid/"
word="$mid/s.yaml:25:18:"
expect 2 "wvbi check: $word wind.mean_speed_ms" -- "$wvbi" check "$mid/s.yaml"
[ ${#word} -eq 512 ] || { echo "FAIL: the test's word is ${#word} bytes"; fail=1; }

# 4. a replay vehicle keeps its type: a change between rows was ignored (the model is chosen at its first row)
rows | sed '4s/,truck,truck,/,car,passenger,/' > rec.csv
expect 2 "rec.csv:4: type: vehicle 't1' is of type 'truck' (vClass truck) in its earlier rows, found type 'car' (vClass passenger)" -- "$wvbi" check replay.yaml
rows | sed '5s/,truck,truck,/,truck,bus,/' > rec.csv
expect 2 "rec.csv:5: type: vehicle 't1' is of type 'truck' (vClass truck) in its earlier rows, found type 'truck' (vClass bus)" -- "$wvbi" check replay.yaml
expect 2 "a vehicle keeps its type" -- "$wvbi" run replay.yaml --records 1 --out c4
[ ! -e c4/vehicles.csv ] || { echo "FAIL: a refused replay wrote results"; fail=1; }

# 5. replay rows in physical ranges: lengths, times, lateral offsets
rng() { # LINE COLUMN-AND-MESSAGE SED-EXPRESSION
  rows | sed "$3" > rec.csv
  expect 2 "rec.csv:$1: $2" -- "$wvbi" check replay.yaml
}
rng 3 "length_m: expected a vehicle length in [0.1, 60] m, found 1e300" '3s/,13.45,/,1e300,/'
rng 3 "length_m: expected a vehicle length in [0.1, 60] m, found 1e-300" '3s/,13.45,/,1e-300,/'
rng 2 "length_m: expected a vehicle length in [0.1, 60] m, found 60.5" '2s/,13.45,/,60.5,/'
rng 8 "t_s: expected a SUMO time in [-1e+06, 1e+06] s, found 1e300" '$a1e300,-,,,,,,,,,'
rng 2 "t_s: expected a SUMO time in [-1e+06, 1e+06] s, found -2e6" '2s/^0,/-2e6,/'
rng 3 "lat_m: expected a lateral offset within half the deck width, found 1e9" '3s/,0$/,1e9/'
rng 3 "lat_m: expected a lateral offset within half the deck width, found -15.5" '3s/,0$/,-15.5/'
rows | sed '2s/,13.45,/,0.1,/; 3s/,13.45,/,60,/; 4s/,0$/,15/' | sed '$a1e6,-,,,,,,,,,' > rec.csv
expect 0 "ok" -- "$wvbi" check replay.yaml

# 6. close wind speeds are plotted: 10 and 10.00001 m/s (the axis checks allow 1e-9 relative) made gnuplot
# fail on xrange [10:10], and the sweep exit 1 with every table written
expect 0 "wrote cw" -- "$wvbi" sweep "$S" --wind-speeds 10,10.00001 "${sw[@]}" --out cw
grep -qx 'set xrange \[7.5:12.5\]' cw/cwc.gp && tail -c 8 cw/cwc.png | grep -q IEND \
  || { echo "FAIL: close wind speeds: $(grep xrange cw/cwc.gp)"; fail=1; }
# driving speeds alike (the axis labelled every tick 80.00000), and an axis end kept exact, not rounded inwards
expect 0 "wrote rv" -- "$wvbi" run "$S" --speed-kmh 80,80.00001 --records 1 --out rv
grep -qx 'set xrange \[70:90\]' rv/ratios_vs_speed.gp || { echo "FAIL: close driving speeds: $(grep xrange rv/ratios_vs_speed.gp)"; fail=1; }
expect 0 "wrote wide" -- "$wvbi" sweep "$S" --wind-speeds 5,10.0000049 "${sw[@]}" --out wide
grep -qx 'set xrange \[5:10.0000049\]' wide/cwc.gp || { echo "FAIL: wind axis end: $(grep xrange wide/cwc.gp)"; fail=1; }
[ $fail -eq 0 ] && echo "numbers: ok"
exit $fail
