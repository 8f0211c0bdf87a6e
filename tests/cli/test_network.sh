#!/usr/bin/env bash
# The bridge in another SUMO network (tests/data/othernet: other edge ids, the
# network turned and moved, a curved approach, the deck in three edges with
# junctions, an on-ramp on the upstream platform, a parallel road beside the
# deck and a road under it): the SUMO convoy gives the straight corridor's
# ratios within 1e-6; no vehicle of the parallel or lower road is analysed;
# on-ramp vehicles are analysed from the moment they are on the platform; an
# axis that misses the network and an edge it lacks exit 2 naming the key and
# the SUMO object, with no results.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
net="$src/tests/data/othernet"
"$net/make-network.sh" "$tmp" || { echo "FAIL: netconvert"; exit 1; }
cp "$net"/*.rou.xml "$net"/*.sumocfg "$tmp/"

# The shipped sumo-convoy.yaml with the other network's axis: A1 at (1000, 500), the deck along (0.8, 0.6).
axis='  axis:\n    points_m: [[1000, 500], [3114.4, 2085.8]]\n    edges: [span1f, span2f, span3f]\n    reverse_edges: [span3b, span2b, span1b]\n    z_m: 0\n'
awk -v axis="$axis" '/^  axis:/ {skip = 1; printf "%s", axis; next} skip && /^    / {next} {skip = 0; print}' \
  "$src/scenarios/sumo-convoy.yaml" | sed "s|sumocfg: sumo/convoy.sumocfg|sumocfg: $tmp/convoy.sumocfg|" > "$tmp/other.yaml"
sed "s|sumocfg: sumo/|sumocfg: $src/scenarios/sumo/|" "$src/scenarios/sumo-convoy.yaml" > "$tmp/straight.yaml"

# 1. Same convoy: per-vehicle ratios (17 digits) and the deck's pedestrian ratios within 1e-6 relative.
"$wvbi" run "$tmp/straight.yaml" --records 1 --out "$tmp/S" > "$tmp/S.log" 2>&1 || { echo "FAIL: straight corridor"; cat "$tmp/S.log"; fail=1; }
"$wvbi" run "$tmp/other.yaml" --records 1 --out "$tmp/O" > "$tmp/O.log" 2>&1 || { echo "FAIL: other network"; cat "$tmp/O.log"; fail=1; }
rel() { # largest relative difference of the numeric fields of two CSV files with the same rows
  paste -d'|' "$1" "$2" | awk -F'|' 'NR > 1 {n = split($1, a, ","); split($2, b, ","); for (i = 1; i <= n; i++)
    if (a[i] != b[i]) { if (a[i] + 0 != a[i] || b[i] + 0 != b[i]) {print "text"; exit}
      d = a[i] - b[i]; d = d < 0 ? -d : d; s = a[i] < 0 ? -a[i] : a[i]; if (s > 0 && d / s > m) m = d / s }}
    END {printf "%.3g\n", m + 0}'; }
for f in r0001.vehicles.csv r0001.deck.csv; do
  r=$(rel "$tmp"/O/cases/*/$f "$tmp"/S/cases/*/$f)
  echo "other network against the straight corridor, $f: largest relative difference $r"
  check "[ \"$r\" != text ] && awk 'BEGIN {exit !($r <= 1e-6)}'" "$f differs by $r (> 1e-6)"
done
check "[ \"\$(tail -n +2 '$tmp/O/vehicles.csv' | cut -d, -f4 | sort | tr '\n' ' ')\" = 'convoy.0 convoy.1 convoy.2 convoy.3 convoy.4 convoy.5 convoy.6 convoy.7 convoy.8 ' ]" \
  "the other network analysed other vehicles than the 9 trucks: $(cut -d, -f4 "$tmp/O/vehicles.csv" | tr '\n' ' ')"

# The recording holds the mapped state only: replayed without the network (no sumocfg, no axis), the same bytes.
rec=$(ls "$tmp"/O/traffic/*.csv 2>/dev/null | head -1)
awk '/^  axis:/ {skip = 1; next} skip && /^    / {next} {skip = 0; print}' "$tmp/other.yaml" \
  | sed "s|  kind: sumo|  kind: replay\n  replay: $rec|; /sumocfg:/d" > "$tmp/replay.yaml"
"$wvbi" run "$tmp/replay.yaml" --records 1 --out "$tmp/P0" > "$tmp/P0.log" 2>&1 || { echo "FAIL: replay without the network"; cat "$tmp/P0.log"; fail=1; }
check "[ -n '$rec' ] && cmp -s '$tmp/O/vehicles.csv' '$tmp/P0/vehicles.csv' && cmp -s \$(ls '$tmp'/O/cases/*/r0001.vehicles.csv) \$(ls '$tmp'/P0/cases/*/r0001.vehicles.csv) && cmp -s '$tmp/O/deck.csv' '$tmp/P0/deck.csv'" "the replay without the network differs from the run on it"

# 2. On-ramp and through traffic towards A2, with cars on the parallel and the lower road.
sed -e "s|$tmp/convoy.sumocfg|$tmp/ramp.sumocfg|; s|truck_convoy, model: truck12|car, model: car|; s|duration_s: 140|duration_s: 120|" \
  -e 's/^wind:/wind:\n  cutoff_hz: 2/' "$tmp/other.yaml" > "$tmp/ramp.yaml"
"$wvbi" traffic record "$tmp/ramp.yaml" --out "$tmp/ramp.csv" > /dev/null 2>&1 || { echo "FAIL: record the ramp traffic"; fail=1; }
# first x of each vehicle on the road: through traffic at the platform's start (its centroid within one 0.1 s step),
# joining traffic where the ramp comes within half the deck width of the axis, 28 m into the platform
first=$(awk -F, 'NR > 1 && $1 != "" && $2 != "-" && !($2 in f) {f[$2] = $7; print $2, $7}' "$tmp/ramp.csv")
check "[ -n \"$first\" ] && ! grep -q '^side\|^low' <<<\"\$first\"" "vehicles of the parallel or lower road on the road: $first"
check "awk '/^app/ {n++; if (\$2 < -340 || \$2 > -336.5) bad = 1} END {exit bad || n < 5}' <<<\"\$first\"" "through vehicles did not enter at the platform's start: $first"
check "awk '/^ramp/ {n++; if (\$2 < -320 || \$2 > -300) bad = 1} END {exit bad || n < 5}' <<<\"\$first\"" "on-ramp vehicles did not enter where the ramp meets the platform: $first"
"$wvbi" run "$tmp/ramp.yaml" --records 1 --out "$tmp/R" > "$tmp/R.log" 2>&1 || { echo "FAIL: ramp run"; cat "$tmp/R.log"; fail=1; }
check "grep -q ',ramp\.0,car,' '$tmp/R/vehicles.csv' && ! cut -d, -f4 '$tmp/R/vehicles.csv' | grep -q '^side\|^low'" "on-ramp vehicles not analysed: $(cut -d, -f4 "$tmp/R/vehicles.csv" | tr '\n' ' ')"

# 3. traffic inspect: the deck's lanes in three edges a direction at the deck's eccentricities, the ramp
# merging, the junction's gap where it meets the platform; the network drawn
out=$("$wvbi" traffic inspect "$tmp/ramp.yaml" --plot "$tmp/P" 2>&1); rc=$?
check "[ $rc -eq 0 ] && [ \$(grep -c '^span[123][fb]_[012] .* deck ' <<<\"\$out\") -eq 18 ] && grep -q '^span2f_0 .*+12.125 .* forward 0 (+0.000)' <<<\"\$out\"" "inspect: deck lanes: $out"
check "grep -q 'warning: lane slip_0 (edge slip) crosses or merges' <<<\"\$out\" && grep -q 'warning: gap in the axis towards A2: no lane covers x = -204.01 to -196.02 m' <<<\"\$out\" && grep -q '^3 warnings' <<<\"\$out\"" "inspect: warnings: $out"
check "! grep -q '^side\\|^low' <<<\"\$out\" && [ -s '$tmp/P/network.png' ] && [ -s '$tmp/P/network.gp' ]" "inspect: other roads listed, or no plot"

# 4. Bad input: exit 2 naming the key and the SUMO object, no results written.
sed 's|points_m: \[\[1000, 500\], \[3114.4, 2085.8\]\]|points_m: [[0, 0], [2643, 0]]|' "$tmp/other.yaml" > "$tmp/miss.yaml"
out=$("$wvbi" run "$tmp/miss.yaml" --records 1 --out "$tmp/M" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'bridge.axis: no lane of the SUMO network lies on the deck' <<<\"\$out\" && [ ! -e '$tmp/M/vehicles.csv' ]" "axis off the network: $rc $out"
sed 's|edges: \[span1f, span2f, span3f\]|edges: [span1f, span2, span3f]|' "$tmp/other.yaml" > "$tmp/noedge.yaml"
out=$("$wvbi" run "$tmp/noedge.yaml" --records 1 --out "$tmp/E" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q \"bridge.axis.edges\[1\]: the network has no edge 'span2'\" <<<\"\$out\" && [ ! -e '$tmp/E/vehicles.csv' ]" "missing edge: $rc $out"
[ $fail -eq 0 ] && echo "other network: ok"
exit $fail
