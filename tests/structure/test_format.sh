#!/usr/bin/env bash
# The format check on the source tree, and on a copy made to fail (a file
# with a statement split oddly), so that the check itself can fail.
set -u
src=$(cd "$1" && pwd)
fail=0
"$src/tests/structure/check_format.sh" "$src" || fail=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/core"
cp "$src/.clang-format" "$tmp/"
printf 'int wvbi_core_odd(int a)\n{\n    return a+\n1;\n}\n' > "$tmp/src/core/odd.c"
printf 'int wvbi_core_even(int a) { return a + 1; }\n' > "$tmp/src/core/even.c"
out=$("$src/tests/structure/check_format.sh" "$tmp" 2>&1); rc=$?
{ [ $rc -eq 1 ] && grep -q "src/core/odd.c: not as .clang-format writes it" <<< "$out" && ! grep -q even.c <<< "$out"; } \
  || { echo "FAIL: the format check missed a misformatted file, or named a formatted one (exit $rc): $out"; fail=1; }
[ $fail -eq 0 ] && echo "format check: ok"
exit $fail
