#!/usr/bin/env bash
# scripts/baselines.sh, the definition of "the same bytes" (docs/design.md):
# one case run by the same program on both sides is identical everywhere
# (exit 0); against a program that changes one number of cases.csv by 1e-3
# and writes one CSV more, it names that file's largest relative difference,
# (awk prints the changed value to 6 digits), its column and row, one changed row, the file found on one side only, and
# every other file identical (exit 1); an unknown case is refused (exit 2).
# Building a commit in a worktree is the same script with BEFORE=COMMIT
# (not run here: a whole build).
#   usage: test_baselines.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }

out=$("$src/scripts/baselines.sh" BEFORE="$wvbi" AFTER="$wvbi" CASES=short-deck-options 2> "$tmp/same.log"); rc=$?
check "[ $rc -eq 0 ]" "the same program on both sides: exit $rc: $out $(tail -3 "$tmp/same.log")"
check "grep -Eq '^  short-deck-options/cases.csv +identical$' <<< \"\$out\"" "cases.csv not identical: $out"
check "grep -Eq '^  short-deck-options/cases/\\*/r\\*.csv +24 files identical$' <<< \"\$out\"" "the 12 analyses' 24 files not counted: $out"
check "grep -q '^[0-9]* files identical, 0 differ, 0 only in one side$' <<< \"\$out\"" "the count line: $out"

# the other side: the same program, then the accident ratio of cases.csv's
# first row times 1.001 and an extra table
cat > "$tmp/changed-wvbi" << EOF
#!/usr/bin/env bash
"$wvbi" "\$@" || exit
while [ \$# -gt 1 ]; do [ "\$1" = --out ] && out=\$2; shift; done
awk -F, -v OFS=, 'NR == 2 {\$8 = \$8 * 1.001} {print}' "\$out/cases.csv" > "\$out/x" && mv "\$out/x" "\$out/cases.csv"
echo a > "\$out/extra.csv"
EOF
chmod +x "$tmp/changed-wvbi"
out=$("$src/scripts/baselines.sh" BEFORE="$wvbi" AFTER="$tmp/changed-wvbi" CASES=short-deck-options 2> "$tmp/diff.log"); rc=$?
check "[ $rc -eq 1 ]" "a changed number: exit $rc: $out $(tail -3 "$tmp/diff.log")"
check "grep -Eq '^  short-deck-options/cases.csv +max_rel 0.00099[89] \\(accident, row 1: [0-9.e-]+ / [0-9.e-]+\\), changed rows 1 of 12$' <<< \"\$out\"" \
  "the change of cases.csv not named as it is: $out"
check "grep -Eq '^  short-deck-options/extra.csv +only in .*changed-wvbi$' <<< \"\$out\"" "the extra file not named: $out"
check "grep -Eq '^  short-deck-options/summary.csv +identical$' <<< \"\$out\"" "summary.csv not identical: $out"
check "grep -q 'files identical, 1 differ, 1 only in one side$' <<< \"\$out\"" "the count line: $out"

"$src/scripts/baselines.sh" BEFORE="$wvbi" AFTER="$wvbi" CASES=no-such-case > /dev/null 2> "$tmp/bad.log"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"CASES: no case 'no-such-case'\" '$tmp/bad.log'" "an unknown case: exit $rc $(cat "$tmp/bad.log")"

[ $fail -eq 0 ] && echo "baselines: ok"
exit $fail
