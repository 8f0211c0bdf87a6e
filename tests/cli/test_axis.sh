#!/usr/bin/env bash
# Nonsense axes are errors (issue 28, item 8), in `wvbi check` (exit 2, at
# the key's line and column) and in `wvbi run` (exit 2), on the small
# network of small_net.sh (a 300 m deck, both carriageways):
# - an axis 330 m long for the 300 m deck (x scaled by 0.909, outside
#   1 +- 0.02), and the same accepted with bridge.axis.scale_tolerance: 0.1;
# - a listed edge with no lane on the deck (the approach, x = -200 to 0 m);
# - a listed edge across the deck at 90 degrees (a road passing under it);
# - the carriageways listed the wrong way round (edges against reverse_edges);
# - a mistyped edge id, with the network's closest ids (edit distance);
# - bridge.axis.half_width_m narrows the mapping, not the deck.
#   usage: test_axis.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
. "$src/tests/cli/small_net.sh"
small_net "$tmp/a" 0 two-way
(cd "$tmp/a" && "$wvbi" check s.yaml > check.log 2>&1) || { echo "FAIL: the small network: $(tail -3 "$tmp/a/check.log")"; fail=1; }
# a road across the deck at 90 degrees (under it): its own nodes, no junction
# with the deck
sed -i 's|</nodes>|<node id="u1" x="150" y="-100"/><node id="u2" x="150" y="100"/></nodes>|' "$tmp/a/n.nod.xml"
sed -i 's|</edges>|<edge id="under" from="u1" to="u2" numLanes="1" speed="14"/></edges>|' "$tmp/a/n.edg.xml"
(cd "$tmp/a" && netconvert --node-files n.nod.xml --edge-files n.edg.xml -o n.net.xml --no-turnarounds true --offset.disable-normalization true > nc.log 2>&1) \
  || { echo "FAIL: netconvert: $(tail -2 "$tmp/a/nc.log")"; fail=1; }
(cd "$tmp/a" && "$wvbi" check s.yaml > check.log 2>&1) || { echo "FAIL: a road under the deck, not listed: $(tail -3 "$tmp/a/check.log")"; fail=1; }
# case NAME SED EXPECT: the scenario edited by SED is refused by check and run with EXPECT
case_() {
  local d="$tmp/$1"
  mkdir -p "$d" && cp "$tmp/a"/n.net.xml "$tmp/a"/t.add.xml "$tmp/a"/r.rou.xml.gz "$tmp/a"/c.sumocfg "$d/"
  sed "$2" "$tmp/a/s.yaml" > "$d/s.yaml"
  local out rc
  out=$(cd "$d" && "$wvbi" check s.yaml 2>&1); rc=$?
  [ $rc -eq 2 ] && grep -q "s.yaml:[0-9]*:[0-9]*: .*$3" <<< "$out" \
    || { echo "FAIL: $1: check exit $rc: $out"; fail=1; }
  out=$(cd "$d" && "$wvbi" run s.yaml --records 1 --out out 2>&1); rc=$?
  [ $rc -eq 2 ] && grep -q "$3" <<< "$out" && [ ! -e "$d/out/vehicles.csv" ] \
    || { echo "FAIL: $1: run exit $rc: $out"; fail=1; }
}
case_ scale 's|points_m: \[\[0, 0\], \[300, 0\]\]|points_m: [[0, 0], [330, 0]]|' \
  "bridge.axis: the axis is 330.0 m long in the network and the deck 300.0 m: x along it would be scaled by 0.9091, outside 1 +- 0.02"
case_ off_deck 's|edges: \[deck\]|edges: [deck, app]|' "bridge.axis.edges\[1\]: edge 'app' has no lane on the deck"
case_ across 's|edges: \[deck\]|edges: [deck, under]|' "bridge.axis.edges\[1\]: edge 'under' runs more than 30 degrees off the axis"
case_ reversed 's|edges: \[deck\]|edges: [deck_b]|; s|reverse_edges: \[deck_b\]|reverse_edges: [deck]|' \
  "bridge.axis.edges\[0\]: edge 'deck_b' runs towards A1, against the list it is in"
case_ mistyped 's|edges: \[deck\]|edges: [dekc]|' "bridge.axis.edges\[0\]: the network has no edge 'dekc' (did you mean 'deck'?)"
# the scale accepted when the user says so
mkdir -p "$tmp/wide" && cp "$tmp/a"/n.net.xml "$tmp/a"/t.add.xml "$tmp/a"/r.rou.xml.gz "$tmp/a"/c.sumocfg "$tmp/wide/"
sed 's|points_m: \[\[0, 0\], \[300, 0\]\]|points_m: [[0, 0], [330, 0]]\n    scale_tolerance: 0.1|' "$tmp/a/s.yaml" > "$tmp/wide/s.yaml"
(cd "$tmp/wide" && "$wvbi" check s.yaml > check.log 2>&1) || { echo "FAIL: scale_tolerance 0.1: $(tail -3 "$tmp/wide/check.log")"; fail=1; }
# the mapping's half-width apart from the deck's width (issue 28, item 5): a
# road beside the 30 m deck whose lane lies 14.4 m off the axis gets wheel
# lines off the deck; bridge.axis.half_width_m: 12 keeps it off the road
# while the deck stays 30 m wide (its wind forces); wider than the deck is refused
small_net "$tmp/side" 0 two-way
sed -i 's|</nodes>|<node id="s1" x="-200" y="16"/><node id="s2" x="500" y="16"/></nodes>|' "$tmp/side/n.nod.xml"
sed -i 's|</edges>|<edge id="side" from="s1" to="s2" numLanes="1" speed="14"/></edges>|' "$tmp/side/n.edg.xml"
(cd "$tmp/side" && netconvert --node-files n.nod.xml --edge-files n.edg.xml -o n.net.xml --no-turnarounds true \
  --offset.disable-normalization true > nc.log 2>&1) || { echo "FAIL: netconvert (side): $(tail -2 "$tmp/side/nc.log")"; fail=1; }
out=$(cd "$tmp/side" && "$wvbi" check s.yaml 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "s.yaml:5:5: bridge.axis: the road lane at e = +14.400 m, from SUMO lane side_0 (edge side), has wheel lines" <<< "$out" \
  || { echo "FAIL: a road beside the deck: check exit $rc: $out"; fail=1; }
sed 's|    edges: \[deck\]|    edges: [deck]\n    half_width_m: 12|' "$tmp/side/s.yaml" > "$tmp/side/s12.yaml"
out=$(cd "$tmp/side" && "$wvbi" check s12.yaml 2>&1); rc=$?
[ $rc -eq 0 ] && grep -q "30.0 m wide" <<< "$out" || { echo "FAIL: half_width_m 12: check exit $rc: $out"; fail=1; }
(cd "$tmp/side" && "$wvbi" traffic inspect s12.yaml > inspect.log 2>&1) && ! grep -q "^side_0 " "$tmp/side/inspect.log" \
  && grep -q "12.00 m either side of the axis" "$tmp/side/inspect.log" \
  || { echo "FAIL: half_width_m 12: inspect: $(head -4 "$tmp/side/inspect.log")"; fail=1; }
# inspect --plot zooms to the road (700 m of road and platforms: x from -162 to 462 m) and draws the
# left-out road beside the deck in a group of its own (issue 28, item 9), without gnuplot's warnings
out=$(cd "$tmp/side" && "$wvbi" traffic inspect s12.yaml --plot plot 2>&1); rc=$?
{ [ $rc -eq 0 ] && grep -q "set xrange \[-162.0:462.0\]" "$tmp/side/plot/network.gp" &&
  grep -q "index 3 using 1:2 with lines .* title 'beside or below (not on it)'" "$tmp/side/plot/network.gp" &&
  grep -q "^-200.0000 14.4000" "$tmp/side/plot/network.dat" && ! grep -q "network.gp\" line" <<< "$out" && [ -s "$tmp/side/plot/network.png" ]; } \
  || { echo "FAIL: inspect --plot: exit $rc: $out"; fail=1; }
sed 's|    edges: \[deck\]|    edges: [deck]\n    half_width_m: 16|' "$tmp/side/s.yaml" > "$tmp/side/s16.yaml"
out=$(cd "$tmp/side" && "$wvbi" check s16.yaml 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "bridge.axis.half_width_m: expected at most half the deck's width (15 m" <<< "$out" \
  || { echo "FAIL: half_width_m 16: check exit $rc: $out"; fail=1; }
[ $fail -eq 0 ] && echo "axis: ok"
exit $fail
