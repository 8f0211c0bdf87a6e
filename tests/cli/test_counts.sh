#!/usr/bin/env bash
# Demand from counts (traffic.counts): for three hours of the shipped 24-hour
# profile (night, morning and evening peak) wvbi builds the SUMO demand with
# SUMO's tools, and the vehicles SUMO drives onto the deck per direction and
# class in the hour (shifted by the 15 s the platform takes) match the
# counts within max(5 %, 2 vehicles); a run on counts goes end to end; a
# class with no SUMO vehicle type, an hour without counts and a bad row exit
# 2 naming the key and the file's line.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
scn="$src/scenarios/counts-evening-peak.yaml"
profile="$src/scenarios/sumo/queensferry-24h.csv"
mkscn() { sed -e "s|sumocfg: sumo/|sumocfg: $src/scenarios/sumo/|" -e "s|file: sumo/|file: $src/scenarios/sumo/|" \
  -e "s|hour: 17|hour: $1|" "$scn"; }
cat > "$tmp/count.add.xml" <<XML
<additional>
    <edgeData id="c_car" file="ed_car.xml" begin="15" end="3615" vTypes="car"/>
    <edgeData id="c_truck" file="ed_truck.xml" begin="15" end="3615" vTypes="truck"/>
    <edgeData id="c_bus" file="ed_bus.xml" begin="15" end="3615" vTypes="bus"/>
</additional>
XML
for h in 3 8 17; do
  mkscn $h > "$tmp/h$h.yaml"
  d="$tmp/d$h"
  "$wvbi" traffic demand "$tmp/h$h.yaml" --out "$d" > "$tmp/d$h.log" 2>&1 || { echo "FAIL: demand for hour $h"; cat "$tmp/d$h.log"; fail=1; continue; }
  (cd "$d" && cp "$tmp/count.add.xml" . && sumo -n "$src/sumo-net/bridge.net.xml" -a "$src/scenarios/sumo/vtypes.add.xml,count.add.xml" \
     -r demand_car.rou.xml,demand_truck.rou.xml,demand_bus.rou.xml --end 3700 --seed 1 --no-step-log true \
     --no-warnings true > sumo.log 2>&1) || { echo "FAIL: SUMO on the demand of hour $h"; fail=1; continue; }
  for c in car truck bus; do
    for dir in forward backward; do
      edge=deck_f; [ $dir = backward ] && edge=deck_b
      want=$(awk -F, -v h=$h -v d=$dir -v c=$c '$1 == h && $2 == d && $3 == c {print $4}' "$profile")
      got=$(grep -o "<edge id=\"$edge\"[^>]*entered=\"[0-9]*\"" "$d/ed_$c.xml" | sed 's/.*entered="\([0-9]*\)"/\1/')
      echo "hour $h $dir $c: counted $want, on the deck $got"
      check "awk -v w=$want -v g=${got:-0} 'BEGIN {d = g - w; if (d < 0) d = -d; t = 0.05 * w; if (t < 2) t = 2; exit !(d <= t)}'" \
        "hour $h $dir $c: $got on the deck against $want counted"
    done
  done
done

# a short run on the counts: SUMO starts on the generated demand, the traffic reaches the deck
mkscn 17 | awk '/^analysis:/ {print; print "  duration_s: 90"; print "  records: 1"; skip = 1; next} skip && /^  (duration_s|records):/ {next} {print}' \
  | sed 's/^wind:/wind:\n  cutoff_hz: 2/' > "$tmp/run.yaml"
"$wvbi" run "$tmp/run.yaml" --out "$tmp/R" > "$tmp/R.log" 2>&1 || { echo "FAIL: run on counts"; cat "$tmp/R.log"; fail=1; }
check "grep -q ',car\\.[0-9]*,car,passenger,' '$tmp/R/vehicles.csv' && grep -q ',truck\\.[0-9]*,truck12,truck,' '$tmp/R/vehicles.csv'" "run on counts: $(head -3 "$tmp/R/vehicles.csv")"

# bad input
sed 's/^17,forward,bus,39$/17,forward,coach,39/' "$profile" > "$tmp/coach.csv"
mkscn 17 | sed "s|file: .*queensferry-24h.csv.*|file: $tmp/coach.csv|" > "$tmp/coach.yaml"
out=$("$wvbi" run "$tmp/coach.yaml" --out "$tmp/C" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q \"traffic.counts.file: $tmp/coach.csv:[0-9]*: class 'coach' has no vehicle type in the SUMO configuration\" <<<\"\$out\" && [ ! -e '$tmp/C/vehicles.csv' ]" "class without a type: $rc $out"
grep -v '^12,' "$profile" > "$tmp/no12.csv"
mkscn 12 | sed "s|file: .*queensferry-24h.csv.*|file: $tmp/no12.csv|" > "$tmp/no12.yaml"
out=$("$wvbi" traffic demand "$tmp/no12.yaml" --out "$tmp/N" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'traffic.counts.hour: .* has no counts for hour 12' <<<\"\$out\"" "hour without counts: $rc $out"
sed '5s/,car,.*/,car,-3/' "$profile" > "$tmp/neg.csv"
mkscn 17 | sed "s|file: .*queensferry-24h.csv.*|file: $tmp/neg.csv|" > "$tmp/neg.yaml"
out=$("$wvbi" traffic demand "$tmp/neg.yaml" --out "$tmp/G" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q \"neg.csv:5: vehicles: expected a count >= 0, found -3\" <<<\"\$out\"" "negative count: $rc $out"
mkscn 17 | sed 's/    hour: 17/    hour: 24/' > "$tmp/h24.yaml"
out=$("$wvbi" traffic demand "$tmp/h24.yaml" --out "$tmp/H" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'traffic.counts.hour: expected an hour of the day 0..23, found 24' <<<\"\$out\"" "hour 24: $rc $out"
[ $fail -eq 0 ] && echo "counts: ok"
exit $fail
