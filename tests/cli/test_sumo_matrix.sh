#!/usr/bin/env bash
# Every shipped SUMO scenario (scenarios/*.yaml with traffic.kind: sumo) and
# the convoy, shrunk to 60 s of traffic on a 70 s wind record cut at 2 Hz,
# swept over two wind speeds (10 and 20 m/s: peak-hour-policy's policy off,
# then on) three ways, one sweep each over all of them: --threads 1,
# --threads 2 and mpirun -np 2. The three give the same bytes of every CSV and of
# manifest.yaml without its timings. Two threads crashed in libsumo's
# Simulation::start (issue 25): the studies of every U loaded the network at
# once.
#   usage: test_sumo_matrix.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }

# A scenario shrunk: its SUMO files found from the copy, 60 s of traffic, a
# 70 s wind record (at least 10 periods of the 0.15 Hz first mode) to 2 Hz.
shrink() {
  local d; d=$(dirname "$1")
  sed -e "s|sumocfg: \([^/ ]\)|sumocfg: $d/\1|" -e "s|^\(    file: \)\([^/ ]\)|\1$d/\2|" "$1" |
    awk '/^[a-z]/ {sec = $1}
         (sec == "wind:" || sec == "analysis:") && /^  duration_s:/ {next}
         {print}
         /^wind:/ {print "  cutoff_hz: 2"; print "  duration_s: 70"}
         /^analysis:/ {print "  duration_s: 60"}'
}
mkdir "$tmp/scn"
n=0
for f in "$src"/scenarios/*.yaml; do
  grep -q '^  kind: sumo' "$f" || continue
  shrink "$f" > "$tmp/scn/$(basename "$f")"
  n=$((n + 1))
done
check "[ $n -ge 9 ]" "only $n SUMO scenarios found in scenarios/"
# with the convoy, as the first command of docs/sweep.md sweeps it beside the peak hour
shrink "$src/scenarios/queensferry-convoy.yaml" > "$tmp/scn/queensferry-convoy.yaml"
cd "$tmp/scn"
args=(*.yaml --wind-speeds 10,20 --speeds-kmh 100 --records 1)

run() { # NAME COMMAND...: a sweep into $tmp/NAME
  local name=$1; shift
  "$@" --out "$tmp/$name" > "$tmp/$name.log" 2>&1
  local rc=$?
  if [ $rc -ne 0 ]; then
    echo "FAIL: $name: exit $rc ($*)"; grep -v '^Warning: empty' "$tmp/$name.log" | tail -5; fail=1
    rm -rf "${tmp:?}/$name" # not compared: its failure is the finding
  fi
}
run t1 "$wvbi" sweep "${args[@]}" --threads 1
run t2 "$wvbi" sweep "${args[@]}" --threads 2
if command -v mpirun > /dev/null; then
  run m2 mpirun --allow-run-as-root --oversubscribe -np 2 "$wvbi" sweep "${args[@]}"
else
  echo "FAIL: mpirun not found (openmpi-bin)"; fail=1
fi

# What ran: every scenario at both U, vehicles on the deck in each, and the
# policy's own recording.
check "[ \$(tail -n +2 '$tmp/t1/cases.csv' | wc -l) -eq $((2 * n + 2)) ]" "cases.csv of --threads 1 has not $((2 * n + 2)) rows"
for f in *.yaml; do
  name=$(sed -n 's/^name: *//p' "$f")
  for U in 10 20; do
    v=$(cat "$tmp/t1/cases/${name}_U${U}_"*/r0001.vehicles.csv 2> /dev/null | tail -n +2 | wc -l)
    check "[ $v -ge 1 ]" "$name at U = $U: no vehicle analysed"
  done
done
check "[ -s '$tmp/t1/traffic/peak-hour-policy_policy1.csv' ]" "peak-hour-policy: no recording with the policy applied"

# The same bytes: every CSV (the same files in each), and the manifest
# without its timings (seconds:, and the traffic reports' time in SUMO).
manifest() {
  tr '\n' ' ' < "$1" | tr -s ' ' | sed -e 's/ seconds: {[^}]*}//' -e 's/; [0-9.]* s in SUMO, [0-9.]* s mapping//g'
}
(cd "$tmp/t1" && find . -name '*.csv' | sort) > "$tmp/files"
check "[ \$(wc -l < '$tmp/files') -gt $((4 * n)) ]" "too few CSV files in the --threads 1 sweep"
for m in t2 m2; do
  [ -d "$tmp/$m" ] || continue
  check "diff -q '$tmp/files' <(cd '$tmp/$m' && find . -name '*.csv' | sort) > /dev/null" "$m: other CSV files than --threads 1"
  while read -r f; do
    check "cmp -s '$tmp/t1/$f' '$tmp/$m/$f'" "$m: $f differs from --threads 1"
  done < "$tmp/files"
  check "[ \"\$(manifest '$tmp/t1/manifest.yaml')\" = \"\$(manifest '$tmp/$m/manifest.yaml')\" ]" \
    "$m: manifest.yaml differs from --threads 1 (timings aside)"
done
# the timings were there to take out (the manifest's fields, not a stale pattern)
check "grep -q '^seconds: {' '$tmp/t1/manifest.yaml' && grep -q 's in SUMO' '$tmp/t1/manifest.yaml'" "manifest timings not found"

[ $fail -eq 0 ] && echo "sumo matrix: ok ($n scenarios x 2 wind speeds, threads 1 and 2 and 2 MPI ranks the same bytes)"
exit $fail
