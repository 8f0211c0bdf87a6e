#!/usr/bin/env bash
# `check` means it (issue 26): what would make a run fail for an input reason
# is refused by `wvbi check` first, naming the file, line and key: a user's
# vehicle file with variants is run (before, the run said "unknown vehicle
# model"); a counts file with a negative count; imported modes whose shapes
# are the same; a deck supported at one point (a mechanism: 0-Hz modes, and
# `wvbi modes` wrote them with exit 0); a convoy's vehicle_history of an id
# it has not; a SUMO axis that misses the network, or names an edge it has
# not; a route file that SUMO refuses only as it reads ahead (the fuzzer's). A SUMO vehicle_history id that never came is a warning of the
# run. `wvbi run --setup-only` stops after the set-up with exit 0 and writes
# no results. An unstable model stops its analysis (test_engine).
#   usage: test_check.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
refused() { # NAME SCENARIO PATTERN [COMMAND]: exit 2 with PATTERN in the message
  local out rc
  out=$("$wvbi" "${4:-check}" "$2" ${4:+--out "$tmp/o-$1"} 2>&1); rc=$?
  check "[ $rc -eq 2 ] && grep -q -- \"$3\" <<< \"\$out\"" "$1: ${4:-check} gave $rc: $out"
}
short=$src/tests/data/short-deck.yaml
cd "$tmp"

# a user's vehicle file with variants (the payload truck's, copied)
mkdir veh
sed "s|^aero: \.\./|aero: $src/data/|" "$src/data/vehicles/truck12-payload.yaml" > veh/mytruck.yaml
sed 's|direction: backward}|direction: backward, model: veh/mytruck.yaml}|' "$short" > variants.yaml
check "'$wvbi' check variants.yaml > /dev/null 2>&1" "a user's vehicle file with variants: check refused it"
"$wvbi" run variants.yaml --records 1 --out "$tmp/v" > v.log 2>&1 || { echo "FAIL: a user's vehicle file with variants: run: $(tail -1 v.log)"; fail=1; }
check "awk -F, 'NR > 1 && \$5 !~ /^mytruck@/ {bad = 1} END {exit bad || NR < 3}' '$tmp/v/vehicles.csv'" "variants: vehicle_model is not mytruck@<variant>"
# counts: a negative count, which check never read
sed 's/^17,forward,car,[0-9]*/17,forward,car,-5/' "$src/scenarios/sumo/queensferry-24h.csv" > counts.csv
sed -e "s|sumocfg: sumo/|sumocfg: $src/scenarios/sumo/|" -e "s|file: sumo/queensferry-24h.csv|file: counts.csv|" \
  "$src/scenarios/counts-evening-peak.yaml" > counts.yaml
refused counts counts.yaml "traffic.counts: .*counts.csv:[0-9]*: vehicles: expected a count >= 0, found -5"

# imported modes: mode 2 given mode 1's shape
"$wvbi" modes "$short" --out "$tmp/m" --no-plot > /dev/null 2>&1 || { echo "FAIL: modes of the short deck"; fail=1; }
awk -F, -v OFS=, 'NR > 1 {$5 = $2; $6 = $3; $7 = $4} {print}' m/shapes.csv > same.csv
cat > import.yaml << YAML
bridge:
  model: import
  import:
    frequencies: m/frequencies.csv
    shapes: same.csv
  deck:
    width_m: 30
    platform_upstream_m: 50
    platform_downstream_m: 50
    lanes_per_direction: 2
    sidewalk_eccentricities_m: [13.5, -13.5]
wind:
  mean_speed_ms: 15
  duration_s: 120
traffic:
  kind: convoy
  convoy: {count: 2, spacing_m: 40, speed_kmh: 80, lane: 0, direction: backward}
YAML
refused same-shapes import.yaml "bridge.import.shapes: the mode shapes on the deck's nodes are not independent.*modes 1 and 2"
# the same modes, independent: accepted (the refusal is of the shapes, not of the import)
sed 's|shapes: same.csv|shapes: m/shapes.csv|' import.yaml > good-import.yaml
check "'$wvbi' check good-import.yaml > /dev/null 2>&1" "imported modes of the short deck refused"

# a deck held at its middle only: a mechanism
sed -e '/name: A1, x_m: 0/d' -e '/name: A2, x_m: 300/d' "$short" > mechanism.yaml
refused mechanism mechanism.yaml "bridge.fe.supports: the deck is a mechanism: .* at 0 Hz .* the supports P1 at 150 m"
refused mechanism-modes mechanism.yaml "bridge.fe.supports: the deck is a mechanism" modes

# output.vehicle_history: the convoy's two trucks are 1 and 2
for id in -5 0 3; do
  printf 'output:\n  vehicle_history: [1, %s]\n' "$id" | cat "$short" - > hist$id.yaml
  refused "history $id" hist$id.yaml "output.vehicle_history\[1\]: expected a vehicle's number, 1 to 2 (the convoy's), found $id"
done
# a SUMO vehicle that never came: the run says so at its end
. "$src/tests/cli/small_net.sh"
small_net "$tmp/sumo" 0
printf 'output:\n  vehicle_history: [2, 999]\n' >> "$tmp/sumo/s.yaml"
"$wvbi" run "$tmp/sumo/s.yaml" --records 1 --out "$tmp/h" > h.log 2>&1 || { echo "FAIL: SUMO run with histories: $(tail -1 h.log)"; fail=1; }
check "grep -q 'warning: .*output.vehicle_history\[1\]: vehicle 999 was never on the road' h.log" "no warning for a history id that never came"
check "! grep -q 'vehicle_history\[0\]' h.log && awk -F, 'NR > 1 && \$2 == 2 {n++} END {exit !(n > 10)}' h/histories/*vehicle_history.csv" \
  "vehicle 2's history missing or warned about"

# the network mapped onto the axis by the check: an axis 500 m off the road, an edge the network has not
sed 's/points_m: \[\[0, 0\], \[300, 0\]\]/points_m: [[0, 500], [300, 500]]/' "$tmp/sumo/s.yaml" > "$tmp/sumo/off.yaml"
refused axis-off "$tmp/sumo/off.yaml" "bridge.axis: no lane of the SUMO network lies on the deck"
sed 's/edges: \[deck\]/edges: [no_such_edge]/' "$tmp/sumo/s.yaml" > "$tmp/sumo/edge.yaml"
refused axis-edge "$tmp/sumo/edge.yaml" "bridge.axis.edges\[0\]: the network has no edge 'no_such_edge'"

# a route file SUMO refuses only as it reads ahead (its closing tag cut): refused by check (it loads every route)
head -n -1 "$tmp/sumo/r.rou.xml" > "$tmp/sumo/cut.rou.xml"
sed 's|r.rou.xml|cut.rou.xml|' "$tmp/sumo/c.sumocfg" > "$tmp/sumo/cut.sumocfg"
sed 's|sumocfg: c.sumocfg|sumocfg: cut.sumocfg|' "$tmp/sumo/s.yaml" > "$tmp/sumo/cut.yaml"
refused route-cut "$tmp/sumo/cut.yaml" "traffic.sumocfg: SUMO does not start on .*cut.sumocfg"

# SUMO's step 2^32 s (the fuzzer's: SUMO's first step ran for minutes): refused, steps of (0, 1] s
sed 's|<step-length value="0.1"/>|<step-length value="4294967296"/>|' "$tmp/sumo/c.sumocfg" > "$tmp/sumo/step.sumocfg"
sed 's|sumocfg: c.sumocfg|sumocfg: step.sumocfg|' "$tmp/sumo/s.yaml" > "$tmp/sumo/step.yaml"
refused step-length "$tmp/sumo/step.yaml" "traffic.sumocfg: .*step.sumocfg: SUMO's step-length is 4.29497e+09 s: expected (0, 1\] s"

# --setup-only: exit 0, SUMO recorded, no results
"$wvbi" run "$tmp/sumo/s.yaml" --setup-only --out "$tmp/so" > so.log 2>&1 || { echo "FAIL: --setup-only: $(tail -1 so.log)"; fail=1; }
check "grep -q 'set up only' so.log && [ -s so/traffic/small-net_policy0.csv ] && [ ! -e so/cases.csv ] && [ -z \"\$(find so/cases -name 'r*.csv')\" ]" \
  "--setup-only: not stopped before the analyses ($(ls so 2> /dev/null | tr '\n' ' '))"

[ $fail -eq 0 ] && echo "check: ok"
exit $fail
