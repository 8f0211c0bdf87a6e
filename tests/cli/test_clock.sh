#!/usr/bin/env bash
# SUMO's clock is honoured (issue 28, item 7), on the small two-lane network
# of small_net.sh (ten cars from t = 0 to 18 s, 0.1-s steps, 40-s analysis):
# - a sumocfg whose begin is 3600 s, with the same flow from 3600 s, gives
#   vehicles.csv byte for byte as the one beginning at 0 (it gave no traffic
#   and ratios of 0, exit 0), and its vehicles are those that SUMO's own
#   fcd-output has on the deck edge from 3600 to 3640 s;
# - an analysis window with no vehicle (begin 3600, the flow long gone) is
#   exit 1 with its reason, and no vehicles.csv;
# - traffic.warmup_s: 10 starts the analysis 10 s after SUMO's begin: the
#   first cars are on the deck at t = 0, and every car enters the deck 10 s
#   earlier than without it (within one SUMO step).
#   usage: test_clock.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
. "$src/tests/cli/small_net.sh"
small_net "$tmp/a" 0
run() { (cd "$1" && "$wvbi" run s.yaml --records 1 --out out > run.log 2>&1); }
run "$tmp/a" || { echo "FAIL: the small network: $(tail -3 "$tmp/a/run.log")"; fail=1; }
# begin 3600, the flow from 3600
cp -r "$tmp/a" "$tmp/b" && rm -rf "$tmp/b/out"
sed -i 's/begin="0" end="20"/begin="3600" end="3620"/' "$tmp/b/r.rou.xml"
sed -i 's|<time>|<time><begin value="3600"/>|' "$tmp/b/c.sumocfg"
run "$tmp/b" || { echo "FAIL: begin 3600: $(tail -3 "$tmp/b/run.log")"; fail=1; }
cmp -s "$tmp/a/out/vehicles.csv" "$tmp/b/out/vehicles.csv" \
  || { echo "FAIL: begin 3600 gave other vehicles than begin 0: $(diff "$tmp/a/out/vehicles.csv" "$tmp/b/out/vehicles.csv" | head -4)"; fail=1; }
(cd "$tmp/b" && sumo -c c.sumocfg --end 3640 --fcd-output fcd.xml --no-step-log true > sumo.log 2>&1) \
  || { echo "FAIL: sumo's fcd-output: $(tail -2 "$tmp/b/sumo.log")"; fail=1; }
fcd=$(/usr/bin/python3 - "$tmp/b/fcd.xml" << 'PY'
import sys, xml.etree.ElementTree as ET
ids = set()
for step in ET.parse(sys.argv[1]).getroot():
    t = float(step.get("time"))
    for v in step:
        if 3600 <= t <= 3640 and v.get("lane", "").startswith("deck_"):
            ids.add(v.get("id"))
print(" ".join(sorted(ids)))
PY
)
ours=$(awk -F, 'NR > 1 {print $4}' "$tmp/b/out/vehicles.csv" | sort | tr '\n' ' ' | sed 's/ $//')
[ -n "$fcd" ] && [ "$fcd" = "$ours" ] || { echo "FAIL: begin 3600: analysed '$ours', SUMO's fcd-output on the deck '$fcd'"; fail=1; }
# an empty window: begin 3600, the cars left at 40 s
cp -r "$tmp/a" "$tmp/c" && rm -rf "$tmp/c/out"
sed -i 's|<time>|<time><begin value="3600"/>|' "$tmp/c/c.sumocfg"
(cd "$tmp/c" && "$wvbi" run s.yaml --records 1 --out out > run.log 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "no vehicle was on the modelled road in the analysis window" "$tmp/c/run.log" && [ ! -e "$tmp/c/out/vehicles.csv" ] \
  || { echo "FAIL: an empty window: exit $rc, $(tail -2 "$tmp/c/run.log")"; fail=1; }
# a warm-up of 10 s
cp -r "$tmp/a" "$tmp/d" && rm -rf "$tmp/d/out"
printf '  warmup_s: 10\n' > "$tmp/d/w.txt"
awk '{print} /^  sumocfg:/ {while ((getline l < "'"$tmp/d/w.txt"'") > 0) print l}' "$tmp/a/s.yaml" > "$tmp/d/s.yaml"
run "$tmp/d" || { echo "FAIL: warm-up: $(tail -3 "$tmp/d/run.log")"; fail=1; }
/usr/bin/python3 - "$tmp/a/out/vehicles.csv" "$tmp/d/out/vehicles.csv" << 'PY' || fail=1
import csv, sys
def enter(p):
    return {r["vehicle_id"]: float(r["t_enter_s"]) for r in csv.DictReader(open(p))}
a, d = enter(sys.argv[1]), enter(sys.argv[2])
bad = []
if set(a) != set(d):
    bad.append("other vehicles: %s against %s" % (sorted(d), sorted(a)))
if not d or min(d.values()) > 0.05:
    bad.append("no car on the deck at t = 0 after the warm-up (first enters at %s s)" % (min(d.values()) if d else "-"))
for k in a:
    if k in d and a[k] >= 10.1 and abs(a[k] - 10 - d[k]) > 0.1 + 1e-9:
        bad.append("%s enters at %.2f s, expected %.2f - 10 within one step" % (k, d[k], a[k]))
for b in bad:
    print("FAIL: warm-up: " + b)
sys.exit(1 if bad else 0)
PY
[ $fail -eq 0 ] && echo "clock: ok"
exit $fail
