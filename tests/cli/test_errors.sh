#!/usr/bin/env bash
# The wvbi command on bad usage and bad scenarios: exit 2, the documented
# message, and no output written.
set -u
wvbi=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() { # expect CODE NEEDLE -- command...
  local code=$1 needle=$2; shift 3
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -qF -- "$needle" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (want $code), output:"; echo "$out"; echo "(wanted: $needle)"; fail=1
  else echo "ok: $*"; fi
}
expect 0 "usage: wvbi <command>" -- "$wvbi" --help
expect 0 "wvbi 0." -- "$wvbi" --version
expect 2 "unknown command 'frobnicate'" -- "$wvbi" frobnicate
expect 2 "usage: wvbi <command>" -- "$wvbi"
expect 0 "usage: wvbi check" -- "$wvbi" check --help
expect 0 "usage: wvbi modes" -- "$wvbi" modes --help
expect 2 "usage: wvbi check" -- "$wvbi" check
expect 2 "cannot open" -- "$wvbi" check "$tmp/missing.yaml"

# getopt_long: --opt=value and unambiguous abbreviations; unknown, ambiguous and valueless options are usage errors
expect 2 "unknown or ambiguous option '--frobnicate'" -- "$wvbi" run x.yaml --frobnicate
expect 2 "unknown or ambiguous option '--s'" -- "$wvbi" run x.yaml --s 1
expect 2 "option '--out' needs a value" -- "$wvbi" modes x.yaml --out
expect 2 "cannot open" -- "$wvbi" modes "$tmp/missing.yaml" --ou="$tmp/m"
expect 2 "cannot open" -- "$wvbi" run "$tmp/missing.yaml" --rec 2 --wind-speed=20

printf 'bridge:\n  model: queensferry-like\n  damping_ratio: 1.5\n' > "$tmp/bad.yaml"
expect 2 "$tmp/bad.yaml:3:18: bridge.damping_ratio: expected a damping ratio in [0, 1), found 1.5" -- "$wvbi" check "$tmp/bad.yaml"
expect 2 "bridge.damping_ratio" -- "$wvbi" modes "$tmp/bad.yaml" --out "$tmp/out"
[ ! -e "$tmp/out" ] || { echo "FAIL: output written for a bad scenario"; fail=1; }
printf 'bridge:\n  model: queensferry-like\n  colour: red\nwind:\n  mean_speed_ms: fast\n' > "$tmp/two.yaml"
out=$("$wvbi" check "$tmp/two.yaml" 2>&1)
grep -qF "two.yaml:3:3: bridge.colour: unknown key" <<<"$out" && grep -qF "two.yaml:5:18: wind.mean_speed_ms: expected a decimal number, found 'fast'" <<<"$out" \
  || { echo "FAIL: both errors not reported: $out"; fail=1; }
exit $fail
