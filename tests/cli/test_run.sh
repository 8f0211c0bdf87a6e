#!/usr/bin/env bash
# wvbi run end to end: the default convoy scenario with 2 records; a run
# interrupted part-way keeps its finished records and says so; bad input;
# wvbi assess-accel on a sinusoid.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }

"$wvbi" run "$src/scenarios/queensferry-convoy.yaml" --records 2 --out "$tmp/run" > "$tmp/run.log" 2>&1
rc=$?
cat "$tmp/run.log"
check "[ $rc -eq 0 ]" "default scenario run exit $rc"
for f in vehicles.csv deck.csv cases.csv summary.csv w95.csv cwc.csv manifest.yaml ratios_vs_speed.png w95.png deck_profile.png; do
  check "[ -s '$tmp/run/$f' ]" "missing $f"
done
check "[ \"\$(head -1 '$tmp/run/vehicles.csv')\" = 'case,record,wind_speed_ms,vehicle_id,vehicle_model,vclass,lane,direction,speed_kmh,t_enter_s,t_exit_s,eta_overturning,eta_sideslip,eta_accident,eta_comfort_centroid,eta_comfort_driver,t_peak_accident_s,x_peak_accident_m,lost_contact,t_wheel_off_s,side_off,removed,mass_kg' ]" "vehicles.csv header"
check "[ \$(tail -n +2 '$tmp/run/vehicles.csv' | wc -l) -eq 18 ]" "9 trucks x 2 records in vehicles.csv"
check "[ \$(tail -n +2 '$tmp/run/deck.csv' | wc -l) -eq \$((263 * 3 * 2)) ]" "deck.csv: 263 nodes x 3 lines x 2 records"
check "grep -q '^queensferry-convoy,20,A,isotropic,0,100,accident,2,' '$tmp/run/summary.csv'" "summary row"
check "[ \$(tail -n +2 '$tmp/run/summary.csv' | wc -l) -eq 7 ]" "7 ratios in summary.csv"
# Ratios are finite and in a physical range.
check "awk -F, 'NR>1 && !(\$14 >= 0 && \$14 < 10 && \$16 > 0 && \$16 < 10) {bad=1} END {exit bad}' '$tmp/run/vehicles.csv'" "ratios out of range"
# Tyres cannot pull: the load transfer ratio is at most 1; time off the road
# within the trip, and > 0 exactly when the vehicle lost contact.
check "awk -F, 'NR>1 && !(\$12 >= 0 && \$12 <= 1 && \$20 >= 0 && \$20 <= \$11 - \$10 && (\$20 > 0) == (\$19 == 1) && (\$21 == 0 || \$19 == 1)) {bad=1} END {exit bad}' '$tmp/run/vehicles.csv'" "wheel-off columns inconsistent"
check "! grep -qi 'nan\\|inf' '$tmp/run/vehicles.csv' '$tmp/run/summary.csv' '$tmp/run/cases.csv'" "inf or NaN in the results"

# Interrupted run: SIGINT after the first record keeps it and says so.
"$wvbi" run "$src/tests/data/short-deck.yaml" --records 400 --out "$tmp/int" > "$tmp/int.log" 2>&1 &
pid=$!
for i in $(seq 1 200); do compgen -G "$tmp/int/cases/*/r0002.csv" > /dev/null && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
check "[ $rc -eq 1 ]" "interrupted run exit $rc (want 1)"
check "grep -q 'stopped: interrupted' '$tmp/int.log'" "interrupted run says so: $(cat "$tmp/int.log")"
n=$(cut -d, -f2 "$tmp/int/vehicles.csv" | tail -n +2 | sort -u | wc -l)
check "[ $n -ge 2 ] && [ $n -lt 400 ]" "interrupted run kept $n finished records"
check "grep -q 'stopped: interrupted' '$tmp/int/manifest.yaml'" "manifest records the stop"

# Bad input: exit 2, nothing written.
out=$("$wvbi" run "$src/scenarios/queensferry-convoy.yaml" --speed-kmh fast --out "$tmp/bad" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'speed-kmh' <<<\"\$out\" && [ ! -e '$tmp/bad' ]" "bad speed: $rc $out"
sed 's/duration_s: 120/duration_s: 35/' "$src/tests/data/short-deck.yaml" > "$tmp/short.yaml"
out=$("$wvbi" run "$tmp/short.yaml" --records 1 --speed-kmh 20 --out "$tmp/bad2" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'the traffic needs' <<<\"\$out\"" "wind record too short: $rc $out"

# The coupling iteration (issue 15, item 4): the default run has no step at
# max_iter; with analysis.coupling_max_iter 1 every step on the deck stops there
# above the tolerance, counted in manifest.yaml with a warning there and on stderr.
check "grep -q '^coupling: {steps_at_max_iter: 0, analyses_at_max_iter: 0}' '$tmp/run/manifest.yaml' && grep -q '^warnings: \[\]' '$tmp/run/manifest.yaml'" "default run: steps at max_iter"
awk '/^analysis:/ {print; print "  coupling_max_iter: 1"; next} {print}' "$src/tests/data/short-deck.yaml" > "$tmp/mi.yaml"
"$wvbi" run "$tmp/mi.yaml" --records 1 --speed-kmh 80 --out "$tmp/mi" > "$tmp/mi.log" 2>&1; rc=$?
n=$(sed -n 's/^coupling: {steps_at_max_iter: \([0-9]*\), analyses_at_max_iter: 1}/\1/p' "$tmp/mi/manifest.yaml" 2>/dev/null)
check "[ $rc -eq 0 ] && [ -n '$n' ] && [ '$n' -gt 100 ] && grep -q 'analysis(es) stopped the coupling iteration at analysis.coupling_max_iter' '$tmp/mi/manifest.yaml' && grep -q 'warning: .* stopped the coupling iteration' '$tmp/mi.log'" "max_iter 1: rc $rc, steps [$n]: $(cat "$tmp/mi.log" | tail -2)"
out=$(awk '/^analysis:/ {print; print "  coupling_tol: 0.1"; next} {print}' "$src/tests/data/short-deck.yaml" > "$tmp/tol.yaml"; "$wvbi" check "$tmp/tol.yaml" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'analysis.coupling_tol' <<<\"\$out\"" "coupling_tol 0.1 accepted: $rc $out"

# An aggregation that fails leaves no table of an earlier one (issue 13): a
# corrupt analysis file, then --resume: exit 1 and no cases.csv or summary.csv.
"$wvbi" sweep "$src/tests/data/short-deck.yaml" --wind-speeds 15 --speeds-kmh 80 --records 1 --out "$tmp/agg" > "$tmp/agg.log" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$tmp/agg/cases.csv' ]" "sweep for the aggregation test: $rc"
f=$(find "$tmp/agg/cases" -name 'r0001.csv' | head -1)
echo "garbage" > "$f"
"$wvbi" sweep "$src/tests/data/short-deck.yaml" --wind-speeds 15 --speeds-kmh 80 --records 1 --out "$tmp/agg" --resume > "$tmp/agg2.log" 2>&1; rc=$?
check "[ $rc -ne 0 ] && [ ! -e '$tmp/agg/cases.csv' ] && [ ! -e '$tmp/agg/summary.csv' ] && [ ! -e '$tmp/agg/manifest.yaml' ]" "stale tables after a failed aggregation: rc $rc, $(ls "$tmp/agg" | tr '\n' ' ')"

# assess-accel: 1.3 m/s2 at 2.385 Hz -> Wk 0.5543, Wd 0.7374 (|W(f)| A / sqrt 2).
awk 'BEGIN {print "t_s,az_ms2"; for (i = 0; i < 30000; i++) {t = i * 0.01; printf "%.2f,%.9f\n", t, 1.3 * sin(2 * 3.14159265358979 * 2.385 * t)}}' > "$tmp/a.csv"
out=$("$wvbi" assess-accel "$tmp/a.csv" --weighting Wk)
check "awk '{v = \$3; exit !(v > 0.5432 && v < 0.5654)}' <<<\"\$out\"" "assess-accel Wk: $out"
out=$("$wvbi" assess-accel "$tmp/a.csv" --weighting Wx 2>&1); rc=$?
check "[ $rc -eq 2 ]" "bad weighting exit $rc"
# --dt must agree with the file's t_s (it silently overrode it); times printed
# at 4 decimals of a 256 Hz record are uniform within their rounding
out=$("$wvbi" assess-accel "$tmp/a.csv" --weighting Wk --dt 0.02 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'disagrees with the time step 0.01 s' <<<\"\$out\"" "--dt against t_s: $rc $out"
out=$("$wvbi" assess-accel "$tmp/a.csv" --weighting Wk --dt 0.01 2>&1); rc=$?
check "[ $rc -eq 0 ]" "--dt equal to t_s: $rc $out"
awk 'BEGIN {print "t_s,az_ms2"; for (i = 0; i < 2560; i++) {t = i / 256; printf "%.4f,%.9f\n", t, 1.3 * sin(2 * 3.14159265358979 * 2.385 * t)}}' > "$tmp/a256.csv"
out=$("$wvbi" assess-accel "$tmp/a256.csv" --weighting Wk 2>&1); rc=$?
check "[ $rc -eq 0 ] && grep -q 'dt = 0.00390625 s' <<<\"\$out\"" "256 Hz at %.4f: $rc $out"
awk -F, -v OFS=, 'NR == 1502 {$1 = $1 + 0.002} {print}' "$tmp/a.csv" > "$tmp/ajit.csv"
out=$("$wvbi" assess-accel "$tmp/ajit.csv" --weighting Wk 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'ajit.csv:1502: t_s' <<<\"\$out\"" "a 2 ms jitter accepted: $rc $out"
[ $fail -eq 0 ] && echo "run CLI: ok"
exit $fail
