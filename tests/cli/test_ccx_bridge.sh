#!/usr/bin/env bash
# The CalculiX model of the queensferry-like bridge: the committed .inp is what
# scripts/make-ccx-bridge.py writes; ccx runs it (12 modes, ~10 s) and the
# imported modes meet the paper's Table 1 targets within 10 % (first vertical,
# first lateral deck mode, second vertical, first torsion); the CSV pair loads
# as a `bridge.model: import` scenario unchanged.
set -u
tool=$1; wvbi=$2; src=$(cd "$3" && pwd)
command -v ccx > /dev/null || { echo "FAIL: ccx not found: install the Debian package calculix-ccx"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
/usr/bin/python3 "$src/scripts/make-ccx-bridge.py" --out "$tmp/gen.inp" || exit 1
if ! cmp -s "$tmp/gen.inp" "$src/data/bridges/queensferry/queensferry.inp"; then
  echo "FAIL: data/bridges/queensferry/queensferry.inp is not what scripts/make-ccx-bridge.py writes: regenerate it"
  fail=1
fi
"$src/scripts/ccx-queensferry.sh" --modes 12 --out "$tmp/run" --tool "$tool" || exit 1
for t in "first vertical" "first lateral (deck)" "second vertical" "first torsion"; do
  grep -q "^$t,.*,yes," "$tmp/run/targets.csv" || { echo "FAIL: $t not within 10 % of the paper"; fail=1; }
done
cat > "$tmp/fe.yaml" <<YAML
bridge:
  model: import
  import:
    frequencies: run/frequencies.csv
    shapes: run/shapes.csv
YAML
"$wvbi" modes "$tmp/fe.yaml" --out "$tmp/m" --no-plot > /dev/null || exit 1
cmp "$tmp/run/frequencies.csv" "$tmp/m/frequencies.csv" || { echo "FAIL: frequencies changed on import"; fail=1; }
cmp "$tmp/run/shapes.csv" "$tmp/m/shapes.csv" || { echo "FAIL: shapes changed on import"; fail=1; }
# bridge.model: ccx: wvbi runs ccx itself, once: the second check finds the run in
# the cache (keyed by the model's content), a changed model is solved again.
mkdir -p "$tmp/cache"
out=$(WVBI_CACHE="$tmp/cache" "$wvbi" check "$src/tests/data/ccx-beam.yaml" 2>&1) || { echo "FAIL: model: ccx: $out"; fail=1; }
grep -q "solving the CalculiX model" <<< "$out" || { echo "FAIL: ccx was not run: $out"; fail=1; }
out=$(WVBI_CACHE="$tmp/cache" "$wvbi" check "$src/tests/data/ccx-beam.yaml" 2>&1) || { echo "FAIL: model: ccx (cached): $out"; fail=1; }
grep -q "solving the CalculiX model" <<< "$out" && { echo "FAIL: ccx ran again for the same model"; fail=1; }
sed 's/^wvbi test: /wvbi test (changed): /' "$src/tests/data/ccx-beam.inp" > "$tmp/beam2.inp"
sed "s|inp: ccx-beam.inp|inp: $tmp/beam2.inp|" "$src/tests/data/ccx-beam.yaml" > "$tmp/beam2.yaml"
out=$(WVBI_CACHE="$tmp/cache" "$wvbi" check "$tmp/beam2.yaml" 2>&1)
grep -q "solving the CalculiX model" <<< "$out" || { echo "FAIL: a changed model was taken from the cache"; fail=1; }
[ "$(ls "$tmp/cache/ccx" | wc -l)" -eq 2 ] || { echo "FAIL: the cache: $(ls "$tmp/cache/ccx")"; fail=1; }
# the key holds the ccx program's bytes, not its name: the same program under
# another path is the same run; another program (one byte more) solves again
mkdir -p "$tmp/bin1" "$tmp/bin2"
cp "$(readlink -f "$(command -v ccx)")" "$tmp/bin1/ccx"
{ cat "$tmp/bin1/ccx"; printf '\0'; } > "$tmp/bin2/ccx"; chmod +x "$tmp/bin2/ccx"
out=$(PATH="$tmp/bin1:$PATH" WVBI_CACHE="$tmp/cache" "$wvbi" check "$src/tests/data/ccx-beam.yaml" 2>&1)
grep -q "solving the CalculiX model" <<< "$out" && { echo "FAIL: the same ccx at another path solved again"; fail=1; }
out=$(PATH="$tmp/bin2:$PATH" WVBI_CACHE="$tmp/cache" "$wvbi" check "$src/tests/data/ccx-beam.yaml" 2>&1)
grep -q "solving the CalculiX model" <<< "$out" || { echo "FAIL: another ccx program was taken from the cache: $out"; fail=1; }
[ $fail -eq 0 ] && echo "ccx bridge: ok"
exit $fail
