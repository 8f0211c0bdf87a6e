#!/usr/bin/env bash
# SUMO-driven traffic: the SUMO convoy reproduces the built-in convoy; a
# recorded run replays to the same bytes; vehicle counts per lane and
# direction match SUMO's own trip output; a vehicle removed mid-bridge is
# flagged; unmapped types and broken configurations are errors; libtraci
# attaches to a headless sumo on a loopback port.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
cfgdir="$src/scenarios/sumo"

# 1. Convoy through SUMO against the built-in convoy: positions within 1 cm, ratios within 1 %.
hist=$'output:\n  vehicle_history: [1, 9]\n  history_every: 100\n'
{ cat "$src/scenarios/queensferry-convoy.yaml"; printf '%s' "$hist"; } > "$tmp/builtin.yaml"
{ sed "s|sumocfg: sumo/|sumocfg: $cfgdir/|" "$src/scenarios/sumo-convoy.yaml"; printf '%s' "$hist"; } > "$tmp/sumo.yaml"
"$wvbi" run "$tmp/builtin.yaml" --records 1 --out "$tmp/b" > "$tmp/b.log" 2>&1 || { echo "FAIL: built-in convoy"; cat "$tmp/b.log"; fail=1; }
"$wvbi" run "$tmp/sumo.yaml" --records 1 --out "$tmp/s" > "$tmp/s.log" 2>&1 || { echo "FAIL: SUMO convoy"; cat "$tmp/s.log"; fail=1; }
check "paste -d, <(tail -n +2 '$tmp/b/vehicles.csv' | cut -d, -f12-16) <(tail -n +2 '$tmp/s/vehicles.csv' | cut -d, -f12-16) | awk -F, '{for (i = 1; i <= 5; i++) {d = \$i - \$(i+5); if (d < 0) d = -d; if (d > 0.01 * \$i) bad = 1}; n++} END {exit bad || n != 9}'" "SUMO convoy ratios differ by more than 1 %"
check "paste -d, <(tail -n +2 '$tmp/b/histories/U20_V100_r1_vehicle_history.csv' | cut -d, -f1,2,3) <(tail -n +2 '$tmp/s/histories/U20_sumo-convoy_r1_vehicle_history.csv' | cut -d, -f1,2,3) | awk -F, '{d = \$3 - \$6; if (d < 0) d = -d; if (\$1 != \$4 || d > 0.01) bad = 1; n++} END {exit bad || n < 100}'" "SUMO convoy positions differ by more than 1 cm"

# A short free-flow run (wind cut-off 2 Hz to keep the test quick).
mk() { sed -e "s|sumocfg: sumo/|sumocfg: $cfgdir/|" -e 's/  duration_s: 600\n//' "$src/scenarios/free-flow.yaml" \
  | awk '/^analysis:/ {print; print "  duration_s: 120"; print "  records: 1"; skip = 1; next} skip && /^  (duration_s|records):/ {next} {print}' \
  | sed 's/^wind:/wind:\n  cutoff_hz: 2/'; }
mk > "$tmp/live.yaml"
# 2. record, replay: same bytes
"$wvbi" traffic record "$tmp/live.yaml" --out "$tmp/rec.csv" > /dev/null 2>&1 || { echo "FAIL: traffic record"; fail=1; }
sed "s|  kind: sumo|  kind: replay\n  replay: rec.csv|; /sumocfg:/d" "$tmp/live.yaml" > "$tmp/replay.yaml"
"$wvbi" run "$tmp/live.yaml" --out "$tmp/L" > "$tmp/L.log" 2>&1 || { echo "FAIL: live run"; cat "$tmp/L.log"; fail=1; }
"$wvbi" run "$tmp/replay.yaml" --out "$tmp/R" > "$tmp/R.log" 2>&1 || { echo "FAIL: replay run"; cat "$tmp/R.log"; fail=1; }
check "cmp -s '$tmp/L/vehicles.csv' '$tmp/R/vehicles.csv' && cmp -s '$tmp/L/deck.csv' '$tmp/R/deck.csv'" "replay differs from live coupling"
# (issue 13) a recording whose time goes back, or whose rows are shuffled, is refused naming the line, no results
awk -F, -v OFS=, 'NR == 200 {$1 = 0} {print}' "$tmp/rec.csv" > "$tmp/back.csv"
{ grep -v '^[0-9]' "$tmp/rec.csv"; grep '^[0-9]' "$tmp/rec.csv" | awk 'BEGIN {srand(2385)} {print rand() "\t" $0}' | sort | cut -f2-; } > "$tmp/shuf.csv"
for bad in back shuf; do
  sed "s|replay: rec.csv|replay: $bad.csv|" "$tmp/replay.yaml" > "$tmp/$bad.yaml"
  out=$("$wvbi" run "$tmp/$bad.yaml" --out "$tmp/B$bad" 2>&1); rc=$?
  check "[ $rc -eq 2 ] && grep -q '$bad.csv:[0-9]*: t_s: expected rows in the order of wvbi traffic record, time never going back' <<<\"\$out\" && [ ! -e '$tmp/B$bad/vehicles.csv' ]" "replay of $bad.csv: $rc $out"
done
check "grep -q 'back.csv:200: t_s' <<<\"\$(\"$wvbi\" run '$tmp/back.yaml' --out '$tmp/Bback2' 2>&1)\"" "time going back not named at line 200"
# 3. counts per lane and direction against SUMO's tripinfo for the same run (vehicles that finished in 120 s;
#    column 22 of vehicles.csv is removed)
sumo -c "$cfgdir/free-flow.sumocfg" --seed 1 --end 120 --no-step-log true --no-warnings true --tripinfo-output "$tmp/ti.xml" > /dev/null 2>&1
theirs=$(grep -o 'departLane="[a-z_]*_[0-9]"' "$tmp/ti.xml" | sed 's/departLane="\(east_b\|west_f\)_\([0-9]\)"/\1 \2/' | sed 's/east_b/backward/; s/west_f/forward/' | sort | uniq -c | awk '{print $2, $3, $1}')
ours=$(awk -F, 'NR > 1 && $11 < 119.9 && $22 == 0 {print $8, $7}' "$tmp/L/vehicles.csv" | sort | uniq -c | awk '{print $2, $3, $1}')
check "[ -n \"$ours\" ] && [ \"$ours\" = \"$theirs\" ]" "counts per direction and lane: ours [$ours] SUMO [$theirs]"

# 4. a vehicle removed mid-bridge (its route ends at 1200 m on the deck) is flagged
cat > "$tmp/cut.rou.xml" <<XML
<routes>
  <vType id="cut_truck" vClass="truck" length="13.45" maxSpeed="25" sigma="0"/>
  <route id="short" edges="east_b deck_b"/>
  <vehicle id="cut" type="cut_truck" route="short" depart="0" departSpeed="max" arrivalPos="1200"/>
  <vehicle id="whole" type="cut_truck" route="short" depart="1" departSpeed="max" arrivalPos="max"/>
</routes>
XML
sed "s|<route-files value=\"free-flow.rou.xml\"/>|<route-files value=\"$tmp/cut.rou.xml\"/>|; s|\"vtypes.add.xml\"|\"$cfgdir/vtypes.add.xml\"|; s|\"../../sumo-net/|\"$src/sumo-net/|" "$cfgdir/free-flow.sumocfg" > "$tmp/cut.sumocfg"
sed "s|sumocfg: .*|sumocfg: cut.sumocfg|" "$tmp/live.yaml" > "$tmp/cut.yaml"
"$wvbi" run "$tmp/cut.yaml" --out "$tmp/C" > "$tmp/C.log" 2>&1 || { echo "FAIL: removal run"; cat "$tmp/C.log"; fail=1; }
check "grep -q '^U20_free-flow,1,20,cut,.*,1,[0-9.e+]*\$' '$tmp/C/vehicles.csv'" "removed vehicle not flagged: $(cat "$tmp/C/vehicles.csv" 2>/dev/null)"
check "grep -q 'removed by SUMO 1' '$tmp/C.log'" "removal not reported"

# 5. an unmapped type and a broken configuration: exit 2 with the reason
grep -v 'match: bus' "$tmp/live.yaml" > "$tmp/unmapped.yaml"
out=$("$wvbi" run "$tmp/unmapped.yaml" --out "$tmp/U" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q \"SUMO vehicle type 'mixed_bus' (vClass bus) is not mapped\" <<<\"\$out\"" "unmapped type: $rc $out"
sed 's|free-flow.rou.xml|missing.rou.xml|' "$cfgdir/free-flow.sumocfg" > "$cfgdir/.broken.sumocfg"
sed "s|sumocfg: .*|sumocfg: $cfgdir/.broken.sumocfg|" "$tmp/live.yaml" > "$tmp/broken.yaml"
out=$("$wvbi" run "$tmp/broken.yaml" --out "$tmp/X" 2>&1); rc=$?
rm -f "$cfgdir/.broken.sumocfg"
check "[ $rc -eq 2 ] && grep -q 'names missing.rou.xml.*which cannot be read' <<<\"\$out\"" "broken sumocfg: $rc $out"
# wvbi check finds what the run would (issue 13): routes SUMO cannot read, a
# step length SUMO refuses; each exit 2 naming the key
mkdir -p "$tmp/cfg"
printf '<routes>\n garbage <<\n' > "$tmp/cfg/bad.rou.xml"
sed -e "s|\"free-flow.rou.xml\"|\"bad.rou.xml\"|" -e "s|\"vtypes.add.xml\"|\"$cfgdir/vtypes.add.xml\"|" -e "s|\"../../sumo-net/|\"$src/sumo-net/|" "$cfgdir/free-flow.sumocfg" > "$tmp/cfg/bad.sumocfg"
sed "s|sumocfg: .*|sumocfg: $tmp/cfg/bad.sumocfg|" "$tmp/live.yaml" > "$tmp/badroutes.yaml"
out=$("$wvbi" check "$tmp/badroutes.yaml" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'traffic.sumocfg: SUMO does not start on' <<<\"\$out\" && grep -q 'bad.rou.xml' <<<\"\$out\"" "check, garbage routes: $rc $out"
sed -e 's|<step-length value="0.1"/>|<step-length value="0"/>|' -e "s|\"free-flow.rou.xml\"|\"$cfgdir/free-flow.rou.xml\"|" -e "s|\"vtypes.add.xml\"|\"$cfgdir/vtypes.add.xml\"|" -e "s|\"../../sumo-net/|\"$src/sumo-net/|" "$cfgdir/free-flow.sumocfg" > "$tmp/cfg/zero.sumocfg"
sed "s|sumocfg: .*|sumocfg: $tmp/cfg/zero.sumocfg|" "$tmp/live.yaml" > "$tmp/zero.yaml"
out=$("$wvbi" check "$tmp/zero.yaml" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'traffic.sumocfg: SUMO does not start on' <<<\"\$out\"" "check, step-length 0: $rc $out"

# 6. libtraci: attach to a headless sumo on a loopback port; same results as libsumo
port=$((20000 + RANDOM % 20000))
sumo -c "$cfgdir/free-flow.sumocfg" --remote-port $port --seed 1 --no-step-log true --no-warnings true \
  --duration-log.disable true > "$tmp/traci-sumo.log" 2>&1 &
sed "s|  kind: sumo|  kind: sumo\n  sumo_port: $port|" "$tmp/live.yaml" > "$tmp/traci.yaml"
"$wvbi" run "$tmp/traci.yaml" --out "$tmp/T" > "$tmp/T.log" 2>&1 || { echo "FAIL: libtraci run"; cat "$tmp/T.log"; fail=1; }
check "cmp -s <(cut -d, -f4- '$tmp/L/vehicles.csv') <(cut -d, -f4- '$tmp/T/vehicles.csv')" "libtraci results differ from libsumo"
kill %1 2>/dev/null; wait
[ $fail -eq 0 ] && echo "SUMO CLI: ok"
exit $fail
