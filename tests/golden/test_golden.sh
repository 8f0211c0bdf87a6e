#!/usr/bin/env bash
# The results of a small sweep against the committed golden ones, and the
# physics version they were made with: results and WVBI_PHYSICS_VERSION change
# together (analyses are reused by a key that holds the version, so results
# that change without a bump would mix with stale ones). After a deliberate
# change of the physics: bump WVBI_PHYSICS_VERSION (include/wvbi/core.h) and
# run scripts/make-golden.sh.
#   usage: test_golden.sh WVBI SOURCE_DIR [--write]
set -u
wvbi=$1; src=$(cd "$2" && pwd); gold="$src/tests/golden"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
code=$("$wvbi" --version | sed -n 's/.*physics version \([0-9]*\).*/\1/p')
[ -n "$code" ] || { echo "FAIL: wvbi --version does not give the physics version"; exit 1; }
"$wvbi" sweep "$src/tests/data/short-deck.yaml" --wind-speeds 12 --speeds-kmh 70,90 --roads A --records 2 \
  --threads 1 --out "$tmp/s" > "$tmp/log" 2>&1 || { echo "FAIL: the golden sweep"; cat "$tmp/log"; exit 1; }
if [ "${3:-}" = --write ]; then
  cp "$tmp/s/cases.csv" "$gold/cases.csv"
  echo "$code" > "$gold/physics_version"
  echo "wrote $gold/cases.csv and physics_version $code"
  exit 0
fi
made=$(cat "$gold/physics_version")
if [ "$made" != "$code" ]; then
  echo "FAIL: the golden results were made with physics version $made, the code is version $code: run scripts/make-golden.sh"
  exit 1
fi
if ! cmp -s "$gold/cases.csv" "$tmp/s/cases.csv"; then
  echo "FAIL: results changed, physics version $code unchanged: if the change is meant, bump WVBI_PHYSICS_VERSION"
  echo "(include/wvbi/core.h) and run scripts/make-golden.sh; differences:"
  diff "$gold/cases.csv" "$tmp/s/cases.csv" | head -10
  exit 1
fi
echo "golden: ok, the results of physics version $code"
