#!/usr/bin/env bash
# A sweep killed with SIGKILL at a random moment, then resumed, gives the bytes
# of an uninterrupted sweep: KILLS times over (default 20), each kill at a new
# random point; no analysis finished before a kill is recomputed.
#   usage: test_sigkill.sh WVBI SOURCE_DIR [KILLS]
set -u
wvbi=$1; src=$(cd "$2" && pwd); kills=${3:-20}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
args=("$src/tests/data/short-deck.yaml" --wind-speeds 10:20:5 --speeds-kmh 60:100:10 --roads A,B --records 3 --threads 2)
"$wvbi" sweep "${args[@]}" --out "$tmp/ref" > /dev/null 2>&1 || { echo "FAIL: the reference sweep"; exit 1; }
/usr/bin/time -f %e -o "$tmp/t_ref" "$wvbi" sweep "${args[@]}" --out "$tmp/timing" > /dev/null 2>&1
t_ref=$(tail -1 "$tmp/t_ref")
for k in $(seq 1 "$kills"); do
  out="$tmp/k$k"
  # a random moment in the first 90 % of a sweep's time
  delay=$(awk -v t="$t_ref" -v s=$RANDOM 'BEGIN {srand(s); printf "%.2f", 0.05 + rand() * 0.9 * t}')
  "$wvbi" sweep "${args[@]}" --out "$out" > /dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
  find "$out/cases" -name 'r*[0-9].csv' -printf '%p %T@ %i\n' 2>/dev/null | sort > "$tmp/before"
  "$wvbi" sweep "${args[@]}" --out "$out" --resume > "$tmp/resume.log" 2>&1 || { echo "FAIL: resume after kill $k ($delay s)"; cat "$tmp/resume.log"; fail=1; continue; }
  cmp -s "$tmp/ref/cases.csv" "$out/cases.csv" || { echo "FAIL: kill $k at $delay s: cases.csv differs"; fail=1; }
  cmp -s "$tmp/ref/cwc.csv" "$out/cwc.csv" || { echo "FAIL: kill $k at $delay s: cwc.csv differs"; fail=1; }
  find "$out/cases" -name 'r*[0-9].csv' -printf '%p %T@ %i\n' | sort > "$tmp/after"
  [ -z "$(comm -23 "$tmp/before" "$tmp/after")" ] || { echo "FAIL: kill $k: a finished analysis was recomputed"; fail=1; }
  echo "kill $k at $delay s: $(wc -l < "$tmp/before") analyses kept, resumed to the same bytes"
  rm -rf "$out"
done
[ $fail -eq 0 ] && echo "SIGKILL x $kills and resume: ok"
exit $fail
