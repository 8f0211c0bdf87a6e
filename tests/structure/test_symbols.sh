#!/usr/bin/env bash
# The exported-symbol prefixes of the built library, and of a small object made
# to fail (a bridge/ source exporting an engine-prefixed function), so that the
# check itself can fail.
set -u
build=$1; src=$(cd "$2" && pwd)
py=/usr/bin/python3
fail=0
$py "$src/tests/structure/check_symbols.py" "$build" || fail=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/src/bridge" "$tmp/b/CMakeFiles/wvbi_obj.dir/src/bridge"
printf 'CMAKE_HOME_DIRECTORY:INTERNAL=%s\n' "$tmp/src" > "$tmp/b/CMakeCache.txt"
printf 'int wvbi_engine_misplaced(void) { return 1; }\nint wvbi_bridge_fine(void) { return 2; }\n' > "$tmp/src/src/bridge/bad.c"
cc -c -o "$tmp/b/CMakeFiles/wvbi_obj.dir/src/bridge/bad.c.o" "$tmp/src/src/bridge/bad.c" || fail=1
out=$($py "$src/tests/structure/check_symbols.py" "$tmp/b" 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "FAIL: the check passed a misplaced symbol (exit $rc): $out"; fail=1; }
grep -q "bad.c.o: exports wvbi_engine_misplaced, expected the prefix wvbi_bridge_" <<< "$out" \
  || { echo "FAIL: misplaced symbol not named: $out"; fail=1; }
grep -q "wvbi_bridge_fine" <<< "$out" && { echo "FAIL: a well-named symbol was reported: $out"; fail=1; }
[ $fail -eq 0 ] && echo "symbols: ok"
exit $fail
