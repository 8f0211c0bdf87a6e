#!/usr/bin/env bash
# Nothing stale (issue 26): a sweep of a small SUMO scenario, then each kind
# of input edited in turn and the sweep resumed: the route file (gzipped),
# the sumocfg, the network, an additional file, the scenario (its seed), a
# counts file and its candidate routes. Each time the resumed sweep records
# the traffic again (it says so) and its cases.csv is a fresh sweep's; an
# edit that changes the traffic changes the results. Before, --resume kept
# the old recording and the old analyses with exit 0.
#   usage: test_stale.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
. "$src/tests/cli/small_net.sh"

d=$tmp/x
small_net "$d" 0 two-way
# the same road with its demand from counts (docs/traffic.md, "Demand from counts")
printf 'hour,direction,class,vehicles\n8,forward,car_t,900\n8,backward,car_t,600\n' > "$d/counts.csv"
printf '<routes>\n<route id="f" edges="app deck exit"/>\n<route id="b" edges="exit_b deck_b app_b"/>\n</routes>\n' > "$d/cand.rou.xml"
sed 's|<route-files value="r.rou.xml.gz"/>||' "$d/c.sumocfg" > "$d/cc.sumocfg"
sed -e 's|sumocfg: c.sumocfg|sumocfg: cc.sumocfg\n  counts: {file: counts.csv, hour: 8, routes: cand.rou.xml}|' -e 's/^name: .*/name: small-counts/' \
  "$d/s.yaml" > "$d/sc.yaml"
cd "$d"

sweep() { # SCENARIO OUT [--resume]
  "$wvbi" sweep "$1" --wind-speeds 15 --records 1 --out "$tmp/$2" "${@:3}" > "$tmp/$2.log" 2>&1 \
    || { echo "FAIL: sweep $*: $(grep -v '^Warning' "$tmp/$2.log" | tail -2)"; fail=1; }
}
# EDIT SCENARIO CHANGES: resume the sweep of SCENARIO after the edit (a shell
# command), against a fresh one; CHANGES=1 when the edit changes the traffic
edited() {
  local name=$1 edit=$2 scn=$3 changes=$4 out=sweep-${3%.yaml}
  cp "$tmp/$out/cases.csv" "$tmp/before.csv"
  eval "$edit" || { echo "FAIL: the edit $name"; fail=1; }
  sweep "$scn" "$out" --resume
  sweep "$scn" "fresh-$name"
  check "grep -q 'again: its inputs changed' '$tmp/$out.log'" "$name edited: the resumed sweep did not record again"
  check "cmp -s '$tmp/$out/cases.csv' '$tmp/fresh-$name/cases.csv'" "$name edited: the resumed sweep's cases.csv is not a fresh sweep's"
  if [ "$changes" = 1 ]; then
    check "! cmp -s '$tmp/before.csv' '$tmp/$out/cases.csv'" "$name edited: the results did not change (the edit proves nothing)"
  fi
}
sweep s.yaml sweep-s
sweep s.yaml sweep-s --resume
check "! grep -q 'recording' '$tmp/sweep-s.log'" "resumed without an edit: the traffic was recorded again"
# from another folder (SUMO gives the files it names joined to the sumocfg's folder)
(cd "$tmp" && sweep x/s.yaml sweep-s --resume)
check "! grep -q 'recording' '$tmp/sweep-s.log'" "resumed from another folder: the traffic was recorded again"
edited routes "zcat r.rou.xml.gz | sed 's/period=\"2\"/period=\"3\"/' | gzip -n > r.tmp && mv r.tmp r.rou.xml.gz" s.yaml 1
edited sumocfg "sed -i 's/step-length value=\"0.1\"/step-length value=\"0.2\"/' c.sumocfg" s.yaml 1
edited network "sed -i 's/speed=\"25\"/speed=\"20\"/' n.edg.xml && netconvert --node-files n.nod.xml --edge-files n.edg.xml -o n.net.xml --no-turnarounds true > /dev/null 2>&1" s.yaml 1
edited additional "sed -i 's/maxSpeed=\"25\"/maxSpeed=\"18\"/' t.add.xml" s.yaml 1
edited scenario "sed -i 's/^  duration_s: 40/  duration_s: 40\n  seed: 7/' s.yaml" s.yaml 1
sweep sc.yaml sweep-sc
sweep sc.yaml sweep-sc --resume
check "! grep -q 'recording' '$tmp/sweep-sc.log'" "counts, resumed without an edit: the traffic was recorded again"
edited counts "sed -i 's/,900\$/,1800/' counts.csv" sc.yaml 1
edited candidate-routes "printf '<!-- edited -->\n' >> cand.rou.xml" sc.yaml 0

[ $fail -eq 0 ] && echo "stale: ok (7 kinds of input edited between a sweep and its --resume, each recorded again)"
exit $fail
