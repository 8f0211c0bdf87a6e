#!/usr/bin/env bash
# The number check on the source tree, and on a small tree made to fail (a
# strtod, a %g in the library), so that the check itself can fail.
set -u
src=$(cd "$1" && pwd)
py=/usr/bin/python3
fail=0
$py "$src/tests/structure/check_numbers.py" "$src" || fail=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/bridge" "$tmp/src/cli" "$tmp/tools"
printf 'double f(const char *s) {\n  return strtod(s, 0); /* strtol( in a comment */\n}\n' > "$tmp/src/bridge/read.c"
printf 'void g(char *b, double v) {\n  snprintf(b, 9, "%%s "\n           "%%.3g", "x", v);\n  wvbi_core_snprintf(b, 9, "%%g", v);\n}\n' > "$tmp/src/bridge/print.c"
printf 'void h(double v) { printf("%%g", v); }\n' > "$tmp/src/cli/main.c"
out=$($py "$src/tests/structure/check_numbers.py" "$tmp" 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "FAIL: the check passed a tree with strtod and %g (exit $rc): $out"; fail=1; }
grep -q 'src/bridge/read.c:2: strtod: a number read outside' <<< "$out" || { echo "FAIL: strtod not named: $out"; fail=1; }
grep -q 'src/bridge/print.c:2: snprintf with %.3g' <<< "$out" || { echo "FAIL: %.3g not named: $out"; fail=1; }
[ "$(wc -l <<< "$out")" -eq 2 ] || { echo "FAIL: more than the two calls reported: $out"; fail=1; }
[ $fail -eq 0 ] && echo "numbers: ok"
exit $fail
