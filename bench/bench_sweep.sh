#!/usr/bin/env bash
# Benchmark of the paper's Fig. 13 workload: 6 wind speeds x 9 driving speeds x
# 3 roads x N records of the convoy on the default bridge, with T threads.
#   bench/bench_sweep.sh [RECORDS] [THREADS]   (default 20 records, 2 threads)
# Prints the wall time, the cost per analysis with reuse, and the cost per
# analysis without reuse (each analysis making its own wind factors, wind
# record, buffeting forces and pavement), from bench_wind and bench_pavement.
set -euo pipefail
cd "$(dirname "$0")/.."
rec=${1:-20}; thr=${2:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
n=$((6 * 9 * 3 * rec))
/usr/bin/time -f '%e %M' -o "$out/time" build/wvbi sweep scenarios/queensferry-convoy.yaml --wind-speeds 0:25:5 \
  --speeds-kmh 60:140:10 --roads perfect,A,B --records "$rec" --out "$out/sweep" --threads "$thr" > /dev/null 2>&1
read -r wall rss < "$out/time"
echo "Fig. 13 workload: 6 U x 9 V x 3 roads x $rec records = $n analyses, $thr threads"
echo "  wall time $wall s, peak memory $((rss / 1024)) MB; $(echo "$wall $n $thr" | awk '{printf "%.3f s of one core per analysis with reuse", $1 * $3 / $2}')"
w=$(build/bench_wind | awk '/factorisation:/ {f = $2} /record: median/ {r = $3} END {print f, r}')
p=$(build/bench_pavement | awk '/median of 5/ {print $4}')
e=$(build/bench_engine | awk '/whole convoy record/ {print $(NF - 4)}')
echo "$w $p $e" | awk '{printf "  without reuse, one analysis: wind factors %.2f + wind record %.2f + pavement %.2f + dynamics and assessment %.2f = %.2f s\n", $1, $2, $3, $4, $1 + $2 + $3 + $4}'
