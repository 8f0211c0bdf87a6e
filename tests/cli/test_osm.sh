#!/usr/bin/env bash
# The OSM example (scenarios/osm/bridge.osm, a two-way bridge way tagged
# bridge=yes in three ways, approach ways, a side street): converted by
# netconvert --osm-files (scenarios/osm/make-network.sh), `traffic inspect`
# finds the deck's twelve lanes at the deck cross-section's eccentricities
# with no warning, and a run with mixed traffic goes end to end.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
cp -r "$src/scenarios/osm" "$tmp/osm"
rm -f "$tmp/osm/bridge.net.xml"
"$tmp/osm/make-network.sh" > "$tmp/net.log" 2>&1 || { echo "FAIL: netconvert --osm-files"; cat "$tmp/net.log"; exit 1; }
sed -e "s|sumocfg: osm/|sumocfg: $tmp/osm/|" "$src/scenarios/osm-bridge.yaml" \
  | awk '/^analysis:/ {print; print "  duration_s: 150"; print "  records: 1"; skip = 1; next} skip && /^  (duration_s|records):/ {next} {print}' \
  | sed 's/^wind:/wind:\n  cutoff_hz: 2/' > "$tmp/osm.yaml"
out=$("$wvbi" traffic inspect "$tmp/osm.yaml" 2>&1); rc=$?
deck=$(grep -cE '^-?20[123]_[01] +->A[12] +(deck|both) .* (forward|backward) [01] \(\+0\.000\)' <<<"$out")
check "[ $rc -eq 0 ] && [ $deck -eq 12 ] && grep -q '^0 warnings' <<<\"\$out\"" "inspect: $deck deck lanes: $out"
check "grep -q '^axis: .* 264[23]\.[0-9]* m along the axis for a deck of 2643.000 m' <<<\"\$out\"" "inspect: axis: $(grep '^axis' <<<"$out")"
"$wvbi" run "$tmp/osm.yaml" --out "$tmp/R" > "$tmp/R.log" 2>&1 || { echo "FAIL: run on the OSM network"; cat "$tmp/R.log"; fail=1; }
classes=$(tail -n +2 "$tmp/R/vehicles.csv" 2>/dev/null | cut -d, -f6 | sort -u | tr '\n' ' ')
check "[ \"$classes\" = 'bus passenger truck ' ]" "mixed traffic analysed: [$classes]"
[ $fail -eq 0 ] && echo "OSM example: ok"
exit $fail
