#!/usr/bin/env bash
# wvbi sweep: the same bytes for 1 thread, 2 threads and 2 MPI ranks; a sweep
# killed with SIGKILL and resumed gives the same cases.csv with no analysis
# recomputed; a failing case is recorded and the others go on.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
scn="$src/tests/data/short-deck.yaml"
args=(--wind-speeds 10:20:5 --speeds-kmh 60:100:20 --roads A,B --records 3)
"$wvbi" sweep "$scn" "${args[@]}" --out "$tmp/t1" --threads 1 > /dev/null 2> "$tmp/t1.log" || { echo "FAIL: serial sweep"; fail=1; }
"$wvbi" sweep "$scn" "${args[@]}" --out "$tmp/t2" --threads 2 > /dev/null 2>&1 || { echo "FAIL: threaded sweep"; fail=1; }
check "[ \$(tail -n +2 '$tmp/t1/cases.csv' | wc -l) -eq 54 ]" "cases.csv: 3 U x 3 V x 2 roads x 3 records"
# Fig. 13's plot data: a record in every one of its 3 ratios x 2 roads blocks
# (gnuplot does not count an empty block: the later curves would take the
# wrong titles), a curve without a critical speed left out of its panel, and
# gnuplot with nothing to warn about
check "[ \$(awk 'BEGIN {RS = \"\"} /\\n[^#]/ {n++} END {print n}' '$tmp/t1/plot_cwc.dat') -eq 6 ]" "plot_cwc.dat: 6 blocks with a record"
check "! grep -q 'no valid points' '$tmp/t1.log'" "gnuplot warned: $(grep -m1 'valid points' "$tmp/t1.log")"
# the curves each panel plots: those whose block has a point, from the data
want=$(awk 'BEGIN {RS = ""} {p = int((NR - 1) / 2); if ($0 !~ /\?/) l[p] = l[p] (l[p] == "" ? "" : " ") (NR - 1) % 2}
  END {printf "\047%s\047, \047%s\047, \047%s\047", l[0], l[1], l[2]}' "$tmp/t1/plot_cwc.dat")
got=$(sed -n 's/^array C\[3\] = \[\(.*\)\]$/\1/p' "$tmp/t1/cwc.gp")
check "[ \"\$got\" = \"\$want\" ]" "cwc.gp plots the curves [$got], expected those with a point [$want]"
check "[ -s '$tmp/t1/cwc.png' ]" "cwc.png drawn"
for f in cases.csv summary.csv cwc.csv; do
  check "cmp -s '$tmp/t1/$f' '$tmp/t2/$f'" "$f differs between 1 and 2 threads"
done
if command -v mpirun > /dev/null; then
  mpirun --allow-run-as-root --oversubscribe -np 2 "$wvbi" sweep "$scn" "${args[@]}" --out "$tmp/m2" > "$tmp/m2.log" 2>&1 \
    || { echo "FAIL: mpirun -np 2"; cat "$tmp/m2.log"; fail=1; }
  for f in cases.csv summary.csv cwc.csv; do
    check "cmp -s '$tmp/t1/$f' '$tmp/m2/$f'" "$f differs between the serial run and 2 MPI ranks"
  done
else
  echo "FAIL: mpirun not found (openmpi-bin)"; fail=1
fi

# Kill a real sweep with SIGKILL part-way, resume it.
big=(--wind-speeds 10:20:5 --speeds-kmh 60:100:10 --roads A,B --records 6)
"$wvbi" sweep "$scn" "${big[@]}" --out "$tmp/ref" > /dev/null 2>&1
"$wvbi" sweep "$scn" "${big[@]}" --out "$tmp/k" > /dev/null 2>&1 &
pid=$!
for i in $(seq 1 400); do
  n=$(find "$tmp/k/cases" -name 'r*[0-9].csv' 2>/dev/null | wc -l)
  [ "$n" -ge 40 ] && break
  sleep 0.01
done
kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
before=$(find "$tmp/k/cases" -name 'r*[0-9].csv' | wc -l)
check "[ $before -gt 0 ] && [ $before -lt 180 ]" "the kill came at a useful moment ($before of 180 analyses done)"
find "$tmp/k/cases" -name 'r*[0-9].csv' -printf '%p %T@ %i\n' | sort > "$tmp/before.txt"
"$wvbi" sweep "$scn" "${big[@]}" --out "$tmp/k" --resume > /dev/null 2>&1 || { echo "FAIL: resume"; fail=1; }
check "cmp -s '$tmp/ref/cases.csv' '$tmp/k/cases.csv'" "resumed cases.csv differs from the uninterrupted run"
find "$tmp/k/cases" -name 'r*[0-9].csv' -printf '%p %T@ %i\n' | sort > "$tmp/after.txt"
check "[ -z \"\$(comm -23 '$tmp/before.txt' '$tmp/after.txt')\" ]" "an analysis finished before the kill was recomputed"
check "[ \$(tail -n +2 '$tmp/k/cases.csv' | wc -l) -eq 180 ]" "no case lost or duplicated"

# A case that fails is recorded with its reason; the sweep goes on and exits 1.
# The failure: the V20 analysis cannot write its vehicles (a folder stands in
# the way of its temporary file); V80 comes after it.
"$wvbi" sweep "$scn" --wind-speeds 15 --speeds-kmh 20,80 --records 1 --out "$tmp/f" > /dev/null 2>&1
d20=$(ls -d "$tmp"/f/cases/*_V20*); d80=$(ls -d "$tmp"/f/cases/*_V80*)
rm -f "$d20"/r0001* "$d80"/r0001*
mkdir "$d20/r0001.vehicles.csv.tmp"
"$wvbi" sweep "$scn" --wind-speeds 15 --speeds-kmh 20,80 --records 1 --out "$tmp/f" --resume > "$tmp/f.log" 2>&1; rc=$?
check "[ $rc -eq 1 ]" "exit code with a failed case: $rc"
check "grep -q 'cannot write' '$d20/r0001.failed'" "failure reason recorded: $(cat "$d20/r0001.failed" 2>/dev/null)"
check "[ -s '$d80/r0001.csv' ]" "the other case went on"
# Input that cannot run is refused before anything runs: a convoy slower than the wind record allows.
sed 's/duration_s: 120/duration_s: 35/' "$scn" > "$tmp/short.yaml"
out=$("$wvbi" sweep "$tmp/short.yaml" --wind-speeds 15 --speeds-kmh 20,80 --records 1 --out "$tmp/g" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'short.yaml:[0-9]*:[0-9]*: wind.duration_s: the traffic needs' <<<\"\$out\" && [ ! -e '$tmp/g/cases' ]" "too slow a convoy refused up front: $rc $out"
# Axes from the scenario's sweep section when the command line gives none.
{ cat "$scn"; printf 'sweep:\n  wind_speeds_ms: [12]\n  speeds_kmh: [70, 90]\n  roads: [A]\n'; } > "$tmp/axes.yaml"
"$wvbi" sweep "$tmp/axes.yaml" --records 1 --out "$tmp/ax" > /dev/null 2>&1 || { echo "FAIL: sweep section"; fail=1; }
check "[ \$(tail -n +2 '$tmp/ax/cases.csv' | wc -l) -eq 2 ] && grep -q '^short-deck,12,A,isotropic,0,90,1,' '$tmp/ax/cases.csv'" "axes from the sweep section"
# records: auto stops when the targets are met (a loose target: after the first round of 2).
{ cat "$scn"; printf 'assessment:\n  target_w95: 5\n  auto_ratios: [accident]\n'; } > "$tmp/auto.yaml"
"$wvbi" sweep "$tmp/auto.yaml" --wind-speeds 12 --speeds-kmh 70 --records auto --out "$tmp/au" --threads 1 > /dev/null 2>&1 || { echo "FAIL: records auto"; fail=1; }
check "[ \$(tail -n +2 '$tmp/au/cases.csv' | wc -l) -eq 2 ]" "records auto with a loose target: $(tail -n +2 "$tmp/au/cases.csv" | wc -l) records (want 2)"
[ $fail -eq 0 ] && echo "sweep CLI: ok"
exit $fail
