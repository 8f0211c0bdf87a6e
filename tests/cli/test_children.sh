#!/usr/bin/env bash
# Children die with their parent (issue 26, item 7), on a CalculiX solve of
# the queensferry model with 40 modes (about 6 s) in a cache of the test's own:
#   1. SIGTERM of `wvbi run` during the solve: exit non-zero within 3 s, no
#      ccx left, no .part folder left;
#   2. Ctrl-C (SIGINT to wvbi's process group, as a terminal sends it) during
#      `wvbi check`: the same (ccx is in a group of its own: wvbi stops it);
#   3. SIGKILL of wvbi during the solve: ccx is gone within 3 s;
#   4. the next check removes the killed run's .part folder, solves and succeeds;
#   5. a cached model.dat cut short (of tests/data/ccx-beam.inp, solved in
#      about a second) is solved again, to the same modes.
#   usage: test_children.sh WVBI SOURCE_DIR
set -u
wvbi=$1; src=$(cd "$2" && pwd)
command -v ccx > /dev/null || { echo "FAIL: ccx not found: install the Debian package calculix-ccx"; exit 1; }
tmp=$(mktemp -d); trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
export WVBI_CACHE=$tmp/cache
awk 'f { sub(/^[0-9]+/, 40); f = 0 } toupper($0) ~ /^\*FREQUENCY/ { f = 1 } { print }' \
  "$src/data/bridges/queensferry/queensferry.inp" > model.inp
sed "s|inp: ../data/bridges/queensferry/queensferry.inp|inp: $tmp/model.inp|" "$src/scenarios/queensferry-fe.yaml" > fe.yaml
grep -q "inp: $tmp/model.inp" fe.yaml || { echo "FAIL: the scenario's inp was not replaced"; exit 1; }

# the ccx processes working in our cache
ccx_pids() {
  local p
  for p in $(pgrep -x ccx); do
    case $(readlink "/proc/$p/cwd" 2>/dev/null) in "$WVBI_CACHE"/*) echo "$p" ;; esac
  done
}
# 0 when pid $1 runs (a zombie does not)
running() { [ -r "/proc/$1/stat" ] && [ "$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null)" != Z ]; }
# waits until ccx solves in our cache for half a second; its pids in $ccx
wait_ccx() {
  ccx=
  for _ in $(seq 1 300); do
    ccx=$(ccx_pids)
    [ -n "$ccx" ] && { sleep 0.5; return 0; }
    sleep 0.1
  done
  echo "FAIL: $1: ccx never started"; fail=1; return 1
}
# 0 when any of the pids runs
any_running() { local p; for p; do running "$p" && return 0; done; return 1; }
# stopped WHAT SIG TARGET PID: after SIG to TARGET (a pid, or -pgid), wvbi
# (PID) and ccx are gone within 3 s, wvbi's exit is non-zero
stopped() {
  local what=$1 sig=$2 target=$3 pid=$4 p
  kill "-$sig" -- "$target"
  for _ in $(seq 1 30); do
    any_running "$pid" $ccx || break
    sleep 0.1
  done
  running "$pid" && { echo "FAIL: $what: wvbi still runs 3 s after SIG$sig"; fail=1; kill -9 "$pid"; }
  for p in $ccx; do running "$p" && { echo "FAIL: $what: ccx ($p) still runs 3 s after SIG$sig"; fail=1; kill -9 "$p"; }; done
  { wait "$pid"; } 2>/dev/null; local rc=$?
  [ "$sig" = KILL ] || [ $rc -ne 0 ] || { echo "FAIL: $what: exit 0 after SIG$sig"; fail=1; }
}

# 1. SIGTERM of a run
"$wvbi" run fe.yaml --records 1 --speed-kmh 100 --out run1 > run1.log 2>&1 &
pid=$!
if wait_ccx "run"; then
  stopped "SIGTERM of run" TERM "$pid" "$pid"
  grep -q "ccx interrupted" run1.log || { echo "FAIL: run: no 'ccx interrupted' in: $(tail -2 run1.log)"; fail=1; }
  [ -z "$(ls cache/ccx | grep '\.part-')" ] || { echo "FAIL: run: left in the cache: $(ls cache/ccx)"; fail=1; }
fi

# 2. Ctrl-C during a check: SIGINT to the process group of wvbi alone (job control puts it in one)
set -m
"$wvbi" check fe.yaml > check2.log 2>&1 &
pid=$!
set +m
if wait_ccx "check"; then
  stopped "Ctrl-C of check" INT "-$pid" "$pid"
  [ -z "$(ls cache/ccx | grep '\.part-')" ] || { echo "FAIL: check: left in the cache: $(ls cache/ccx)"; fail=1; }
fi

# 3. SIGKILL during the solve: ccx dies with wvbi; its .part folder stays
"$wvbi" check fe.yaml > check3.log 2>&1 &
pid=$!
wait_ccx "check (SIGKILL)" && stopped "SIGKILL of check" KILL "$pid" "$pid"
ls cache/ccx | grep -q '\.part-' || { echo "FAIL: SIGKILL: no .part folder for step 4 to remove: $(ls cache/ccx)"; fail=1; }

# 4. the next solve removes it, solves and succeeds
"$wvbi" check fe.yaml > check4.log 2>&1 || { echo "FAIL: the solve after the kills: $(tail -3 check4.log)"; fail=1; }
grep -q "solving the CalculiX model" check4.log || { echo "FAIL: step 4 did not solve"; fail=1; }
[ "$(ls cache/ccx)" = "$(ls cache/ccx | grep -v '\.')" ] && [ "$(ls cache/ccx | wc -l)" -eq 1 ] \
  || { echo "FAIL: the cache after step 4: $(ls cache/ccx)"; fail=1; }

# 5. model.dat cut short: solved again, to the same modes
export WVBI_CACHE=$tmp/beam-cache
"$wvbi" modes "$src/tests/data/ccx-beam.yaml" --out b1 --no-plot > beam1.log 2>&1 || { echo "FAIL: the beam: $(tail -3 beam1.log)"; fail=1; }
dat=$(ls -d beam-cache/ccx/*/model.dat)
head -c $(( $(stat -c %s "$dat") / 2 )) "$dat" > cut.dat && cat cut.dat > "$dat"
"$wvbi" modes "$src/tests/data/ccx-beam.yaml" --out b2 --no-plot > beam2.log 2>&1 || { echo "FAIL: a model.dat cut short: $(tail -3 beam2.log)"; fail=1; }
grep -q "solving the CalculiX model" beam2.log || { echo "FAIL: a model.dat cut short was not solved again"; fail=1; }
cmp -s b1/frequencies.csv b2/frequencies.csv && cmp -s b1/shapes.csv b2/shapes.csv \
  || { echo "FAIL: the modes solved again differ"; fail=1; }
"$wvbi" modes "$src/tests/data/ccx-beam.yaml" --out b3 --no-plot > beam3.log 2>&1 && ! grep -q "solving" beam3.log \
  || { echo "FAIL: the run solved again is not reused: $(tail -2 beam3.log)"; fail=1; }
[ "$(ls beam-cache/ccx | wc -l)" -eq 1 ] || { echo "FAIL: the beam's cache: $(ls beam-cache/ccx)"; fail=1; }
[ $fail -eq 0 ] && echo "children die with their parent: ok"
exit $fail
