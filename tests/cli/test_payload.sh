#!/usr/bin/env bash
# Vehicles that vary: the trucks and buses of payload-classes.yaml carry
# payload variants drawn per vehicle from (seed, SUMO id): a sweep on 1 and on
# 2 threads gives the same vehicles with the same masses (every analysis file
# the same bytes), each vehicle the same variant in both records, and the
# masses those of the vehicle files' variants.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
sed -e "s|sumocfg: sumo/|sumocfg: $src/scenarios/sumo/|" "$src/scenarios/payload-classes.yaml" \
  | awk '/^analysis:/ {print; print "  duration_s: 60"; skip = 1; next} skip && /^  (duration_s|records):/ {next} {print}' \
  | sed 's/^wind:/wind:\n  cutoff_hz: 2/' > "$tmp/p.yaml"
for t in 1 2; do
  "$wvbi" sweep "$tmp/p.yaml" --wind-speeds 20 --records 2 --threads $t --out "$tmp/T$t" > "$tmp/T$t.log" 2>&1 \
    || { echo "FAIL: sweep on $t threads"; tail -5 "$tmp/T$t.log"; fail=1; }
done
n=0
for f in $(cd "$tmp/T1" && find cases -name 'r*.vehicles.csv' | sort); do
  n=$((n + 1))
  check "cmp -s '$tmp/T1/$f' '$tmp/T2/$f'" "$f differs between 1 and 2 threads"
done
check "[ $n -eq 2 ]" "expected 2 analyses, found $n"
r1=$(ls "$tmp"/T1/cases/*/r0001.vehicles.csv 2>/dev/null); r2=$(ls "$tmp"/T1/cases/*/r0002.vehicles.csv 2>/dev/null)
# the same variant for the same vehicle in both records; the masses of the variants
# (the mass_kg column found by its header)
mc=$(head -1 "$r1" | tr ',' '\n' | grep -nx mass_kg | cut -d: -f1)
check "[ -n '$mc' ]" "no mass_kg column in $r1"
check "[ -n '$r1' ] && cmp -s <(cut -d, -f1,2,$mc '$r1' | sort) <(cut -d, -f1,2,$mc '$r2' | sort)" "variants differ between records"
masses=$(tail -n +2 "$r1" | cut -d, -f2,$mc | sort -u | tr '\n' ' ')
echo "models and masses: $masses"
check "grep -q 'truck12-payload@empty,7500 ' <<<'$masses' && grep -q 'truck12-payload@full,18000 ' <<<'$masses' && grep -q 'car,1300 ' <<<'$masses'" "masses: $masses"
check "! grep -q 'truck12-payload,\|bus-payload,' <<<'$masses'" "a truck or bus without its variant: $masses"
[ $fail -eq 0 ] && echo "payload variants: ok"
exit $fail
