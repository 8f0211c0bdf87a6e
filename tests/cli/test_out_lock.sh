#!/usr/bin/env bash
# One writer per --out (issue 26, item 3): while a sweep runs, a second sweep,
# a resumed one or a run into its folder is refused with exit 2 naming the
# holder's pid, writes nothing, and the first gives the bytes it gives alone;
# after a kill -9 of the holder (its pid still in DIR/.wvbi-lock) the next
# sweep proceeds: the kernel dropped the lock.
#   usage: test_out_lock.sh WVBI SOURCE_DIR
set -u
wvbi=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
S="$src/tests/data/short-deck.yaml"
args=("$S" --wind-speeds 10:20:5 --speeds-kmh 60:100:10 --roads A,B --records 20 --threads 1)
tables=(cases.csv summary.csv w95.csv cwc.csv)
"$wvbi" sweep "${args[@]}" --out ref > ref.log 2>&1 || { echo "FAIL: the sweep alone"; cat ref.log; exit 1; }

# start_holder DIR ARGS...: a sweep of ARGS into DIR in the background (pid in
# $holder), once it holds the folder (its pid in .wvbi-lock); also once it
# writes its cases/ without (a wvbi with no lock: the rest then shows what a
# second writer does), or has ended
start_holder() {
  "$wvbi" sweep "${@:2}" --out "$1" > "$1.log" 2>&1 &
  holder=$!
  for _ in $(seq 1 300); do
    [ "$(cat "$1/.wvbi-lock" 2>/dev/null)" = "$holder" ] && return 0
    [ -d "$1/cases" ] || kill -0 $holder 2>/dev/null || break
    [ -d "$1/cases" ] && break
    sleep 0.1
  done
  echo "FAIL: the sweep into $1 (pid $holder) does not hold $1/.wvbi-lock"; fail=1
}

# refused DIR CMD...: exit 2 with "DIR is in use by process $holder"
refused() {
  local dir=$1; shift
  local out; out=$("$@" 2>&1); local rc=$?
  if [ $rc -ne 2 ] || ! grep -qF "$dir is in use by process $holder" <<< "$out"; then
    echo "FAIL: [$rc, want 2] $*: wanted '$dir is in use by process $holder', got: $(head -c 300 <<< "$out")"; fail=1
  fi
  kill -0 $holder 2>/dev/null || { echo "FAIL: the holder ended before '$*' was refused: inconclusive"; fail=1; }
}

# 1. a second sweep, a resumed one and a run into a running sweep's folder
start_holder shared "${args[@]}"
refused shared "$wvbi" sweep "${args[@]}" --out shared
refused shared "$wvbi" sweep "${args[@]}" --out shared --resume
refused "$tmp/./shared/" "$wvbi" sweep "${args[@]}" --out "$tmp/./shared/"
refused shared "$wvbi" run "$S" --records 1 --out shared
wait $holder || { echo "FAIL: the first sweep exited $? beside refused ones"; cat shared.log; fail=1; }
for t in "${tables[@]}"; do
  cmp -s "ref/$t" "shared/$t" || { echo "FAIL: shared/$t is not the bytes of the sweep alone"; fail=1; }
done

# 2. a refused command writes and removes nothing: a finished folder held by
# another process's fcntl lock (a run would remove its analyses first)
cp -a ref held
/usr/bin/python3 -c 'import fcntl, os, sys, time
f = open(sys.argv[1] + "/.wvbi-lock", "a+"); fcntl.lockf(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
f.truncate(0); f.write("%d\n" % os.getpid()); f.flush(); print("held", flush=True); time.sleep(120)' held > held.txt &
holder=$!
for _ in $(seq 1 100); do grep -q held held.txt 2>/dev/null && break; sleep 0.1; done
snapshot() { find held -printf '%p %s %T@ %i\n' | sort; }
snapshot > before.txt
refused held "$wvbi" run "$S" --records 1 --out held
refused held "$wvbi" sweep "${args[@]}" --out held --resume
snapshot > after.txt
cmp -s before.txt after.txt || { echo "FAIL: a refused command changed the folder:"; diff before.txt after.txt | head; fail=1; }
kill $holder; wait $holder 2>/dev/null

# 3. kill -9 of the holder: no stale lock, the next sweep resumes to the same bytes
small=("$S" --wind-speeds 10,20 --speeds-kmh 80 --records 2)
"$wvbi" sweep "${small[@]}" --out ref2 > ref2.log 2>&1 || { echo "FAIL: the small sweep alone"; cat ref2.log; exit 1; }
start_holder killed "${small[@]}"
kill -9 $holder; wait $holder 2>/dev/null
[ "$(cat killed/.wvbi-lock 2>/dev/null)" = "$holder" ] || { echo "FAIL: killed/.wvbi-lock does not hold the killed pid"; fail=1; }
out=$("$wvbi" sweep "${small[@]}" --out killed --resume 2>&1) || { echo "FAIL: the sweep after kill -9: $out"; fail=1; }
for t in cases.csv summary.csv; do
  cmp -s "ref2/$t" "killed/$t" || { echo "FAIL: killed/$t after kill -9 and resume differs"; fail=1; }
done
[ $fail -eq 0 ] && echo "one writer per --out: ok"
exit $fail
