#!/usr/bin/env bash
# wvbi built without SUMO, MPI and OpenMP (-DWVBI_SUMO=OFF -DWVBI_MPI=OFF
# -DWVBI_OPENMP=OFF) and with the generic x86-64 code alone (-DWVBI_NO_CLONES:
# no AVX2 clones of the step's loops and products): convoy and replay
# scenarios run and give the bytes of the full build, to the last digit of
# each record's file (cases/); traffic.kind: sumo is refused with a message
# that says why.
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
cmake -S "$src" -B "$tmp/b" -DCMAKE_BUILD_TYPE=Release -DWVBI_SUMO=OFF -DWVBI_MPI=OFF -DWVBI_OPENMP=OFF \
  -DWVBI_BUILD_TESTS=OFF -DWVBI_WERROR=ON -DCMAKE_C_FLAGS=-DWVBI_NO_CLONES > "$tmp/cfg.log" 2>&1 || { echo "FAIL: configure"; tail -20 "$tmp/cfg.log"; exit 1; }
cmake --build "$tmp/b" -j 2 --target wvbi > "$tmp/build.log" 2>&1 || { echo "FAIL: build"; grep -E "error|Error" "$tmp/build.log" | head; exit 1; }
lite="$tmp/b/wvbi"
cd "$tmp"
# convoy: the same bytes as the full build
"$wvbi" run "$src/tests/data/short-deck.yaml" --records 1 --out full > /dev/null 2>&1 || { echo "FAIL: full build run"; fail=1; }
"$lite" run "$src/tests/data/short-deck.yaml" --records 1 --out lite > /dev/null 2>&1 || { echo "FAIL: convoy run without SUMO/MPI/OpenMP"; fail=1; }
cmp -s full/vehicles.csv lite/vehicles.csv && diff -r full/cases lite/cases > /dev/null \
  || { echo "FAIL: convoy results differ from the full build"; fail=1; }
# replay of a recording made by the full build
sed -e "s|sumocfg: sumo/|sumocfg: $src/scenarios/sumo/|" "$src/scenarios/free-flow.yaml" \
  | awk '/^analysis:/ {print; print "  duration_s: 60"; skip = 1; next} skip && /^  duration_s:/ {next} {print}' \
  | sed 's/^wind:/wind:\n  cutoff_hz: 2/' > live.yaml
"$wvbi" traffic record live.yaml --out rec.csv > /dev/null 2>&1 || { echo "FAIL: traffic record"; fail=1; }
sed "s|  kind: sumo|  kind: replay\n  replay: rec.csv|; /sumocfg:/d" live.yaml > replay.yaml
"$wvbi" run replay.yaml --records 1 --out rfull > /dev/null 2>&1 || { echo "FAIL: full build replay"; fail=1; }
"$lite" run replay.yaml --records 1 --out rlite > /dev/null 2>&1 || { echo "FAIL: replay without SUMO"; fail=1; }
cmp -s rfull/vehicles.csv rlite/vehicles.csv && diff -r rfull/cases rlite/cases > /dev/null \
  || { echo "FAIL: replay results differ from the full build"; fail=1; }
# SUMO asked of a build without it
out=$("$lite" run live.yaml --records 1 --out x 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "built without SUMO (WVBI_SUMO=OFF)" <<< "$out" || { echo "FAIL: kind: sumo without SUMO: $rc $out"; fail=1; }
# threads without OpenMP: one, said
out=$("$lite" sweep "$src/tests/data/short-deck.yaml" --wind-speeds 10 --speeds-kmh 80 --records 1 --threads 2 --out sw 2>&1); rc=$?
[ $rc -eq 0 ] && grep -q "built without OpenMP" <<< "$out" || { echo "FAIL: sweep without OpenMP: $rc $out"; fail=1; }
[ $fail -eq 0 ] && echo "build options: ok"
exit $fail
