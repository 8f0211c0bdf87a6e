#!/usr/bin/env bash
# Regression tests of the hardening issue: nothing stale, nothing mixed,
# nothing absurd accepted. Each block names the item it guards.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
. "$src/tests/cli/expect.sh"
S="$src/tests/data/short-deck.yaml"
sw=(--speeds-kmh 80 --records 1)

# 1. a changed scenario (same name) is never reused: refused without --resume, a new key with it
"$wvbi" sweep "$S" --wind-speeds 10 "${sw[@]}" --out st > /dev/null 2>&1
sed 's/mean_speed_ms: 15/mean_speed_ms: 15\n  intensity_u: 0.3/' "$S" > short-deck.yaml
expect 2 "add --resume" -- "$wvbi" sweep short-deck.yaml --wind-speeds 10 "${sw[@]}" --out st
"$wvbi" sweep short-deck.yaml --wind-speeds 10 "${sw[@]}" --out st --resume > /dev/null 2>&1
[ "$(ls st/cases | wc -l)" -eq 2 ] || { echo "FAIL: a changed scenario reused the old analyses: $(ls st/cases)"; fail=1; }
# 2. keys never alias: two U equal to 6 digits, two scenarios of one name
"$wvbi" sweep "$S" --wind-speeds 10,10.0000001 "${sw[@]}" --out al > /dev/null 2>&1
[ "$(ls al/cases | wc -l)" -eq 2 ] && [ "$(tail -n +2 al/cases.csv | cut -d, -f8- | sort -u | wc -l)" -eq 2 ] \
  || { echo "FAIL: U 10 and 10.0000001 share results"; fail=1; }
# two scenarios of one name in a sweep, or one file twice: refused naming both, nothing written
expect 2 "short-deck.yaml:2:7: name: 'short-deck' is also the name of $S" -- "$wvbi" sweep "$S" short-deck.yaml --wind-speeds 10 "${sw[@]}" --out nm
expect 2 "sweep: the scenario ./short-deck.yaml is given twice (also as short-deck.yaml)" -- "$wvbi" sweep short-deck.yaml ./short-deck.yaml --wind-speeds 10 "${sw[@]}" --out nm
[ ! -e nm ] || { echo "FAIL: a refused sweep of duplicated scenarios wrote output"; fail=1; }
# a scenario's name is a plain folder name: no path, no line break, no hidden folder
for n in '../../../escaped' '.hidden' '"two\nlines"' "$(printf 'x%.0s' {1..64})"; do
  sed "s|^name: .*|name: $n|" "$S" > named.yaml
  expect 2 "named.yaml:2:7: name: expected 1 to 63 characters of A-Z, a-z, 0-9, '.', '_' and '-'" -- "$wvbi" sweep named.yaml --wind-speeds 10 "${sw[@]}" --out nmd
done
[ ! -e nmd ] && [ ! -e ../escaped ] && [ ! -e ../../escaped ] || { echo "FAIL: a refused name wrote output"; fail=1; }
sed "s|^name: .*|name: Short_deck-2.b|" "$S" > named.yaml
expect 0 "ok" -- "$wvbi" check named.yaml
# the values of an axis each once, and told apart in the results (scenario and command line alike)
dup() { # KEY-IN-MESSAGE SED-EXPRESSION
  sed "$2" "$S" > dup.yaml
  expect 2 "dup.yaml:$1" -- "$wvbi" check dup.yaml
}
dup "33:24: sweep.wind_speeds_ms[1]: expected each value once, found 10 m/s a second time (also at [0])" 's/^analysis:/sweep:\n  wind_speeds_ms: [10, 10]\nanalysis:/'
dup "33:24: analysis.speeds_kmh[2]: expected each value once, found 80 km/h a second time (also at [0])" 's/^analysis:/analysis:\n  speeds_kmh: [80, 90, 80]/'
dup "33:20: sweep.speeds_kmh[1]: expected each value once" 's/^analysis:/sweep:\n  speeds_kmh: [80, 80]\nanalysis:/'
dup "33:25: sweep.wheel_radius_m[1]: expected each value once" 's/^analysis:/sweep:\n  wheel_radius_m: [0.5, 0.5]\nanalysis:/'
dup "33:14: sweep.roads[1]: expected each value once, found 'B' a second time" 's/^analysis:/sweep:\n  roads: [B, B]\nanalysis:/'
dup "33:24: sweep.correlations[1]: expected each value once, found 'full'" 's/^analysis:/sweep:\n  correlations: [full, full]\nanalysis:/'
dup "33:24: sweep.wind_speeds_ms[1]: expected values that differ by at least 1e-09 relative, found 10.000000000000002 m/s next to 10 at [0]: they would be indistinguishable in the results" 's/^analysis:/sweep:\n  wind_speeds_ms: [10, 10.000000000000002]\nanalysis:/'
expect 2 "--wind-speeds: the values 10 and 10.000000000000002 differ by less than 1e-09 relative: they would be indistinguishable in the results" -- "$wvbi" sweep "$S" --wind-speeds 10,10.000000000000002 "${sw[@]}" --out c4
expect 2 "--speeds-kmh: the values 80 and 80.000000000010004 differ by less than 1e-09 relative" -- "$wvbi" sweep "$S" --wind-speeds 10 --speeds-kmh 80,80.00000000001 --records 1 --out c4
[ ! -e c4 ] || { echo "FAIL: a refused axis wrote output"; fail=1; }
# 3. absurd vehicle parameters are refused before the dynamics; no result holds NaN
mkdir -p v && sed 's/^body_mass_kg: .*/body_mass_kg: 1e300/' "$src/data/vehicles/truck12.yaml" > v/heavy.yaml
sed 's|tyre_damping_ns_m: .*|tyre_damping_ns_m: 1e300|' "$src/data/vehicles/truck12.yaml" > v/damped.yaml
for f in heavy damped; do
  sed "s|direction: backward}|direction: backward, model: v/$f.yaml}|" "$S" > "$f.yaml"
  expect 2 "a physical range" -- "$wvbi" check "$f.yaml"
done
# vehicle files: every error at file:line:col: key, also for values libcyaml cannot read; wheel_height_m in a range
vbad() { # MESSAGE SED-EXPRESSION
  sed "$2" "$src/data/vehicles/truck12.yaml" | sed "s|^aero: .*|aero: $src/data/vehicle_aero/high-sided-lorry.csv|" > v/bad.yaml
  sed "s|direction: backward}|direction: backward, model: v/bad.yaml}|" "$S" > vbad.yaml
  expect 2 "traffic.convoy.model: v/bad.yaml:$1" -- "$wvbi" check vbad.yaml
}
vbad "9:15: body_mass_kg: expected a value in [10, 100000] (a physical range), found 1e+300" 's/^body_mass_kg: .*/body_mass_kg: 1e300/'
vbad "9:15: body_mass_kg: expected a decimal number, found '.nan'" 's/^body_mass_kg: .*/body_mass_kg: .nan/'
vbad "9:15: body_mass_kg: expected a single value, found a list" 's/^body_mass_kg: .*/body_mass_kg: [1, 2]/'
vbad "18:17: wheel_height_m: expected a value in [0, 5] (a physical range), found 100" 's/^wheel_height_m: .*/wheel_height_m: 100/'
# an aero table that cannot be read: named after the vehicle file's key (the fuzzer's absolute path named no file
# of the user's)
sed "s|^aero: .*|aero: /./no-such-dir/lorry.csv|" "$src/data/vehicles/truck12.yaml" > v/bad.yaml
sed "s|direction: backward}|direction: backward, model: v/bad.yaml}|" "$S" > vbad.yaml
expect 2 "traffic.convoy.model: v/bad.yaml:32:7: aero: /./no-such-dir/lorry.csv: cannot open" -- "$wvbi" check vbad.yaml
# 4. assess-accel assesses only what it can
awk 'BEGIN {print "t_s,az_ms2"; for (i = 0; i < 3000; i++) {t = i * 0.01; printf "%.2f,%.9f\n", t, 1.3 * sin(2 * 3.14159265358979 * 2.385 * t)}}' > a.csv
expect 2 "expected a time step in [1e-05, 1] s" -- "$wvbi" assess-accel a.csv --weighting Wk --dt 1e-300
expect 2 "expected a time step in [1e-05, 1] s" -- "$wvbi" assess-accel a.csv --weighting Wk --dt -0.01
awk -F, 'NR == 2 {print $1 ",1e200"; next} {print}' a.csv > big.csv
expect 2 "big.csv:2: column 'az_ms2': expected an acceleration within" -- "$wvbi" assess-accel big.csv --weighting Wk
awk -F, 'NR == 50 {print "0," $2; next} {print}' a.csv > back.csv
expect 2 "back.csv:50: t_s = 0 s: expected uniform sampling" -- "$wvbi" assess-accel back.csv --weighting Wk
awk -F, 'NR == 50 {print $1 + 0.004 "," $2; next} {print}' a.csv > jitter.csv
expect 2 "expected uniform sampling" -- "$wvbi" assess-accel jitter.csv --weighting Wk
# 6. records have an upper bound; the statistics hold any number
expect 2 "expected N in [1, 100000] or auto" -- "$wvbi" run "$S" --records 100001 --out r6
# 9. check checks what run needs
sed 's|direction: backward}|direction: backward, model: no-such-model}|' "$S" > unknown.yaml
expect 2 "unknown.yaml:" -- "$wvbi" check unknown.yaml
expect 2 "traffic.convoy.model: unknown vehicle model 'no-such-model'" -- "$wvbi" check unknown.yaml
printf 'topology: twelve-dof\nbody_mass_kg: 4480\n' > v/broken.yaml
sed 's|direction: backward}|direction: backward, model: v/broken.yaml}|' "$S" > broken.yaml
expect 2 "traffic.convoy.model:" -- "$wvbi" check broken.yaml
truck() { sed "s|^aero: .*|aero: $src/data/vehicle_aero/high-sided-lorry.csv|" "$src/data/vehicles/truck12.yaml" > "$1"; }
mkdir -p elsewhere && truck v/relative-to-the-scenario.yaml
sed 's|direction: backward}|direction: backward, model: v/relative-to-the-scenario.yaml}|' "$S" > rel.yaml
(cd elsewhere && expect 0 "ok" -- "$wvbi" check ../rel.yaml) || fail=1
long="$tmp/$(printf 'a-rather-long-folder-name-%.0s' 1 2 3)"; mkdir -p "$long"; truck "$long/truck.yaml"
sed "s|direction: backward}|direction: backward, model: $long/truck.yaml}|" "$S" > long.yaml
expect 0 "ok" -- "$wvbi" check long.yaml
# check refuses what run refuses: no traffic
sed 's/  kind: convoy/  kind: none/' "$S" > none.yaml
expect 2 "none.yaml:30:9: traffic.kind: the analysis needs traffic (a traffic section with kind convoy, sumo or replay)" -- "$wvbi" check none.yaml
expect 2 "none.yaml:30:9: traffic.kind: the analysis needs traffic (a traffic section with kind convoy, sumo or replay)" -- "$wvbi" run none.yaml --out c9
expect 2 "none.yaml:30:9: traffic.kind: the analysis needs traffic" -- "$wvbi" sweep none.yaml --wind-speeds 10 "${sw[@]}" --out c9
[ ! -e c9 ] || { echo "FAIL: a scenario without traffic wrote output"; fail=1; }
# a convoy whose vehicles overlap: refused at the spacing, naming the model and its length
sed 's/spacing_m: 40/spacing_m: 1/' "$S" > overlap.yaml
expect 2 "overlap.yaml:31:33: traffic.convoy.spacing_m: expected at least the length of the convoy's vehicle, truck12, 13.45 m long" -- "$wvbi" check overlap.yaml
sed 's/spacing_m: 40/spacing_m: 13.45/' "$S" > touching.yaml
expect 0 "ok" -- "$wvbi" check touching.yaml
# 10. single-track models run
for m in quarter_car moving_force; do
  sed "s|direction: backward}|direction: backward, model: $m}|" "$S" > "$m.yaml"
  expect 0 "wrote" -- "$wvbi" run "$m.yaml" --records 1 --out "$m"
done
# 11. absurd values are refused by check, each at its key
absurd() { # KEY-PATH-IN-MESSAGE SED-EXPRESSION
  sed "$2" "$S" > absurd.yaml
  expect 2 "$1" -- "$wvbi" check absurd.yaml
}
absurd "analysis.dt_s: expected a value in" 's/^analysis:/analysis:\n  dt_s: 1000/'
absurd "analysis.dt_s: expected a value in" 's/^analysis:/analysis:\n  dt_s: 1e-300/'
absurd "analysis.duration_s: expected a value in" 's/^analysis:/analysis:\n  duration_s: 1e9/'
absurd "wind.mean_speed_ms: expected a value in" 's/mean_speed_ms: 15/mean_speed_ms: 1e9/'
absurd "wind.duration_s: expected a value in" 's/duration_s: 120/duration_s: 1e12/'
absurd "wind.point_spacing_m: expected a value in" 's/^wind:/wind:\n  point_spacing_m: 1e-12/'
absurd "traffic.convoy.count: expected a value in" 's/count: 2,/count: 4000000000,/'
absurd "bridge.deck.joint_length_m: expected a value in" 's/    width_m: 30/    width_m: 30\n    joint_length_m: 1e6/'
absurd "wind.air_density_kg_m3: expected a value in" 's/^wind:/wind:\n  air_density_kg_m3: 1e300/'
absurd "output.deck_history_m[0]: expected a point on the deck" 's/^analysis:/output:\n  deck_history_m: [1e6]\nanalysis:/'
absurd "analysis.duration_s: expected at most the wind record" 's/^analysis:/analysis:\n  duration_s: 500/'
# 15. command-line values are checked, never changed
expect 2 "--seed: expected an integer in [0, 18446744073709551615], found '-1'" -- "$wvbi" run "$S" --seed -1 --out c15
expect 2 "found '123456789012345678901'" -- "$wvbi" run "$S" --seed 123456789012345678901 --out c15
expect 2 "--wind-speeds: at most 64 values" -- "$wvbi" sweep "$S" --wind-speeds 0:1000:1 "${sw[@]}" --out c15
for t in 0 -4 4294967297; do expect 2 "--threads: expected an integer in [1, 1024]" -- "$wvbi" sweep "$S" --wind-speeds 10 "${sw[@]}" --threads $t --out c15; done
expect 2 "--roads: expected at most 8 different" -- "$wvbi" sweep "$S" --wind-speeds 10 "${sw[@]}" --roads A,B,C,D,E,F,G,H,perfect --out c15
expect 2 "--wheel-radius: expected wheel radii in [0, 1.5) m" -- "$wvbi" sweep "$S" --wind-speeds 10 "${sw[@]}" --wheel-radius 5 --out c15
expect 2 "--speed-kmh: expected V or A:B:STEP in km/h (0 < V <= 300)" -- "$wvbi" run "$S" --speed-kmh 400 --out c15
expect 2 "--speeds-kmh: the value 80 is given twice" -- "$wvbi" sweep "$S" --wind-speeds 10 --speeds-kmh 80,80 --records 1 --out c15
expect 2 "--out: expected a folder" -- "$wvbi" run "$S" --out ""
expect 2 "--wind-speed: expected U or A:B:STEP or U1,U2,... in m/s (0 <= U <= 100), found '200'" -- "$wvbi" run "$S" --wind-speed 200 --out c15
expect 2 "--wind-speeds: expected U or A:B:STEP or U1,U2,... in m/s (0 <= U <= 100), found '10,101'" -- "$wvbi" sweep "$S" --wind-speeds 10,101 "${sw[@]}" --out c15
expect 2 "--wind-speed: expected a wind speed in [0, 100] m/s (as wind.mean_speed_ms), found '200'" -- "$wvbi" wind "$S" --record 1 --wind-speed 200 --out c15
for root in / // /. /..; do expect 2 "--out: expected a folder for the results, found '$root', the file system's root" -- "$wvbi" run "$S" --out "$root"; done
expect 2 "--out: expected a folder for the results, found '$S', an existing file" -- "$wvbi" sweep "$S" --wind-speeds 10 "${sw[@]}" --out "$S"
[ ! -e c15 ] || { echo "FAIL: a refused command wrote output"; fail=1; }
# analysis.records beyond any integer: the range, not the length of a text
sed 's/^  records: 2/  records: 18446744073709551616/' "$S" > rec.yaml
expect 2 "rec.yaml:33:12: analysis.records: expected a number of records in [1, 100000] or auto, found '18446744073709551616'" -- "$wvbi" check rec.yaml
sed "s/^  records: 2/  records: ''/" "$S" > rec.yaml
expect 2 "analysis.records: expected a number of records in [1, 100000] or auto, found ''" -- "$wvbi" check rec.yaml
# 16. a full disk: every write checked, the run exits 1 naming what is incomplete, no truncated file kept
( trap '' XFSZ; ulimit -f 30; "$wvbi" run "$S" --records 2 --out full > full.log 2>&1; echo $? > full.rc )
[ "$(cat full.rc)" -eq 1 ] && grep -q "incomplete:.*not drawn" full.log || { echo "FAIL: a full disk: rc $(cat full.rc) $(tail -2 full.log)"; fail=1; }
for png in full/*.png; do
  [ -e "$png" ] || continue
  tail -c 8 "$png" | grep -q IEND || { echo "FAIL: truncated $png kept"; fail=1; }
done
( trap '' XFSZ; ulimit -f 8; "$wvbi" run "$S" --records 2 --out full2 > full2.log 2>&1; echo $? > full2.rc )
[ "$(cat full2.rc)" -eq 1 ] && grep -q "cannot write: File too large" full2.log && [ ! -e full2/vehicles.csv ] \
  || { echo "FAIL: a full disk during the analyses: rc $(cat full2.rc) $(tail -1 full2.log)"; fail=1; }
# 17. an estimate before a huge run: refused beyond --max-memory
expect 2 "exceed the 50 MB of --max-memory" -- "$wvbi" run "$src/scenarios/queensferry-convoy.yaml" --records 1 --max-memory 50M --out c17
[ ! -e c17/cases.csv ] || { echo "FAIL: a refused run wrote results"; fail=1; }
[ $fail -eq 0 ] && echo "hardening: ok"
exit $fail
