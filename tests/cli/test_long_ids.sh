#!/usr/bin/env bash
# Ids, names and paths of any length (issue 26): a SUMO network whose node,
# edge (so lane), vehicle type and flow (so vehicle) ids have 64, 255 and
# 4096 characters gives the same results as the same network with short ids,
# every id written whole; its recording replays to the live bytes; a short
# recording with its ids made 64, 255 and 4096 characters long replays to the
# short one's results; vehicle files named with 64 and 250 characters
# (+ .yaml: a file system's longest name) are the model's whole name in the
# results; a scenario 4000 characters deep in folders runs, and one deeper
# than PATH_MAX is refused with the reason. Before, ids were
# cut at 63 characters (a replay vehicle made again at every step: ten times
# the rows), and the axis and the vehicles map refused longer ids.
#   usage: test_long_ids.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
. "$src/tests/cli/small_net.sh"

run() { # SCENARIO OUT
  "$wvbi" run "$1" --records 1 --out "$2" > "$2.log" 2>&1 || { echo "FAIL: run $1: $(tail -2 "$2.log")"; fail=1; }
}
# vehicles.csv but its vehicle_id column (4th)
but_ids() { cut -d, -f1-3,5- "$1"; }
ids_of() { awk -F, 'NR > 1 {print length($4)}' "$1" | sort -u | tr '\n' ' '; }

small_net "$tmp/n0" 0
run "$tmp/n0/s.yaml" "$tmp/r0"
check "[ \$(tail -n +2 '$tmp/r0/vehicles.csv' | wc -l) -eq 10 ]" "short ids: not the flow's 10 cars"
for n in 64 255 4096; do
  small_net "$tmp/n$n" "$n"
  run "$tmp/n$n/s.yaml" "$tmp/r$n"
  check "cmp -s <(but_ids '$tmp/r0/vehicles.csv') <(but_ids '$tmp/r$n/vehicles.csv')" "SUMO ids of $n characters: other results than short ids"
  check "cmp -s '$tmp/r0/deck.csv' '$tmp/r$n/deck.csv'" "SUMO ids of $n characters: another deck.csv"
  check "[ \"\$(ids_of '$tmp/r$n/vehicles.csv')\" = '$((n + 2)) ' ]" "SUMO ids of $n characters: vehicle ids of lengths $(ids_of "$tmp/r$n/vehicles.csv")"
done

# the 4096-character recording replays to the live bytes
"$wvbi" traffic record "$tmp/n4096/s.yaml" --out "$tmp/n4096/rec.csv" > "$tmp/rec.log" 2>&1 || { echo "FAIL: traffic record"; cat "$tmp/rec.log"; fail=1; }
sed 's|  kind: sumo|  kind: replay\n  replay: rec.csv|; /sumocfg:/d' "$tmp/n4096/s.yaml" > "$tmp/n4096/replay.yaml"
run "$tmp/n4096/replay.yaml" "$tmp/p4096"
check "cmp -s '$tmp/r4096/vehicles.csv' '$tmp/p4096/vehicles.csv'" "the replay of 4096-character ids differs from the live run"
# a short recording, its vehicle ids made long
"$wvbi" traffic record "$tmp/n0/s.yaml" --out "$tmp/n0/rec.csv" > "$tmp/rec0.log" 2>&1 || { echo "FAIL: traffic record (short)"; fail=1; }
sed 's|  kind: sumo|  kind: replay\n  replay: rec.csv|; /sumocfg:/d' "$tmp/n0/s.yaml" > "$tmp/n0/replay.yaml"
run "$tmp/n0/replay.yaml" "$tmp/p0"
for n in 64 255 4096; do
  long=$(pad v "$n")
  awk -F, -v OFS=, -v p="$long" '/^#/ || $1 == "t_s" || $2 == "lane" || $2 == "-" {print; next} {$2 = p "_" $2; print}' \
    "$tmp/n0/rec.csv" > "$tmp/n0/rec$n.csv"
  sed "s|replay: rec.csv|replay: rec$n.csv|" "$tmp/n0/replay.yaml" > "$tmp/n0/replay$n.yaml"
  run "$tmp/n0/replay$n.yaml" "$tmp/p0_$n"
  check "cmp -s <(but_ids '$tmp/p0/vehicles.csv') <(but_ids '$tmp/p0_$n/vehicles.csv')" \
    "replay ids of $n characters: other results than short ids ($(tail -n +2 "$tmp/p0_$n/vehicles.csv" | wc -l) rows)"
done

# vehicle files of long names: the model's whole name in the results
for n in 64 250; do
  name=$(pad car "$n")
  sed "s|^aero: \.\./|aero: $src/data/|" "$src/data/vehicles/car.yaml" > "$tmp/n0/$name.yaml"
  sed "s|model: car}|model: $name.yaml}|" "$tmp/n0/replay.yaml" > "$tmp/n0/vf$n.yaml"
  run "$tmp/n0/vf$n.yaml" "$tmp/v$n"
  check "awk -F, -v m='$name' 'NR > 1 && \$5 != m {bad = 1} END {exit bad || NR < 2}' '$tmp/v$n/vehicles.csv'" \
    "a vehicle file named with $n characters: vehicle_model is not its whole name"
  check "cmp -s <(cut -d, -f1-4,6- '$tmp/p0/vehicles.csv') <(cut -d, -f1-4,6- '$tmp/v$n/vehicles.csv')" \
    "a vehicle file named with $n characters: other results than car"
done

# a vehicle file named by a path of 4096 characters: refused at the documented limit (PATH_MAX), the key named
sed "s|model: car}|model: $(pad "$tmp/v" 4091).yaml}|" "$tmp/n0/replay.yaml" > "$tmp/n0/vf4096.yaml"
out=$("$wvbi" check "$tmp/n0/vf4096.yaml" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'vehicles\[0\].model: expected a text of at most 4095 characters' <<< \"\$out\"" \
  "a vehicle file path of 4096 characters: exit $rc, $(tail -c 300 <<< "$out")"

# a scenario 4000 characters deep
p=$tmp/deep
while [ ${#p} -lt 3900 ]; do p="$p/$(pad d 200)"; done
mkdir -p "$p" && cp "$tmp/n0/s.yaml" "$tmp/n0/c.sumocfg" "$tmp/n0/n.net.xml" "$tmp/n0/r.rou.xml" "$p/"
run "$p/s.yaml" "$tmp/deep-out"
check "cmp -s '$tmp/r0/vehicles.csv' '$tmp/deep-out/vehicles.csv'" "a scenario ${#p} characters deep: other results"

# a scenario path longer than the kernel's PATH_MAX: refused, the reason kept (the path shortened in the middle)
p=$tmp/deeper
for i in $(seq 1 18); do p="$p/$(pad d 230)"; done
out=$("$wvbi" check "$p/s.yaml" 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q '\.\.\..*/s.yaml: cannot open: File name too long' <<< \"\$out\"" \
  "a scenario path of ${#p} characters: exit $rc, $(tail -c 200 <<< "$out")"

[ $fail -eq 0 ] && echo "long ids: ok (SUMO and replay ids of 64, 255 and 4096 characters, vehicle files, a deep scenario path)"
exit $fail
