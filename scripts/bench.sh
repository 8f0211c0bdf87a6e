#!/usr/bin/env bash
# make bench [QUICK=1] [BEFORE=COMMIT]: every benchmark of wvbi (issue 15) on
# a Release build, and docs/performance.md written from them.
#   scripts/bench.sh [--quick] [--before COMMIT] [--build DIR] [--out FILE]
# Environment (the make variables of the same names are passed on):
#   QUICK=1          one repetition and a 2-record Fig. 13 workload: checks the
#                    machinery, its figures are not reference figures
#   BEFORE=COMMIT    also build COMMIT in a git worktree under ${TMPDIR:-/tmp}
#                    and run the benchmarks that exist in both with it ("before"
#                    column), and compare the Fig. 13 sweeps' cases.csv
#   BUILD=DIR        the Release build (default build)
#   BENCH_REPS=N     repetitions of every figure but the Fig. 13 workload (5; quick 1)
#   FIG13_RECORDS=N  records of the Fig. 13 workload (20; quick 2)
#   FIG13_REPS=N     repetitions of the Fig. 13 workload (1: 15 min each before issue 15)
#   BENCH_KEEP_BEFORE=1  keep the BEFORE worktree and build for the next run
# The raw output of every program is kept in BUILD/bench-logs/.
set -euo pipefail
{ # read whole before it runs: editing this file during a run does not change the run
cd "$(dirname "$0")/.."
root=$PWD

quick=${QUICK:-}
before=${BEFORE:-}
build=${BUILD:-build}
out=docs/performance.md
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=1 ;;
    --before) before=$2; shift ;;
    --build) build=$2; shift ;;
    --out) out=$2; shift ;;
    *) echo "usage: scripts/bench.sh [--quick] [--before COMMIT] [--build DIR] [--out FILE]" >&2; exit 2 ;;
  esac
  shift
done
[ "$quick" = 0 ] && quick=
if [ -n "$quick" ]; then
  reps=${BENCH_REPS:-1}; records=${FIG13_RECORDS:-2}; steps=2000
else
  reps=${BENCH_REPS:-5}; records=${FIG13_RECORDS:-20}; steps=4000
fi
fig_reps=${FIG13_REPS:-1}
mkdir -p "$build"
build=$(cd "$build" && pwd)
jobs=${JOBS:-2}
py=/usr/bin/python3
[ -x "$py" ] || py=python3

work=$(mktemp -d "${TMPDIR:-/tmp}/wvbi-bench.XXXXXX")
logs=$build/bench-logs
res=$work/results.txt # lines "SIDE KEY VALUE"; a KEY given several times holds repetitions
before_dir=
cleanup() {
  rm -rf "$work"
  if [ -n "$before_dir" ] && [ -z "${BENCH_KEEP_BEFORE:-}" ]; then
    git -C "$root" worktree remove --force "$before_dir/src" 2> /dev/null || true
    rm -rf "$before_dir"
  fi
}
trap cleanup EXIT
t_start=$(date +%s)
log() { echo "bench [$(date +%H:%M:%S)] $*" >&2; }
put() { echo "$1 $2 $3" >> "$res"; }

targets="wvbi bench_step bench_engine bench_wind bench_pavement"

# --- the builds -------------------------------------------------------------
log "Release build in $build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j "$jobs" --target $targets > /dev/null
mkdir -p "$logs"
rm -f "$logs"/*.log "$logs"/*.txt "$logs"/*.csv

if [ -n "$before" ]; then
  sha=$(git rev-parse --short=7 "$before^{commit}")
  before_dir=${TMPDIR:-/tmp}/wvbi-bench-before-$sha
  if [ ! -d "$before_dir/src" ]; then
    mkdir -p "$before_dir"
    git worktree add --detach "$before_dir/src" "$sha" > /dev/null 2>&1
  fi
  # The same benchmark programs on the old library where its API allows:
  # bench_step (new), bench_engine and bench_pavement (unchanged since aa71ac1
  # but for the repetitions and the flop count); bench_wind stays the old one.
  for f in bench_util.h bench_flops.h bench_step.c bench_engine.c bench_pavement.c; do
    cp "bench/$f" "$before_dir/src/bench/$f"
  done
  log "Release build of $sha in $before_dir (worktree src, build)"
  cmake -S "$before_dir/src" -B "$before_dir/build" -DCMAKE_BUILD_TYPE=Release > "$logs/before-build.log" 2>&1
  for t in $targets; do
    cmake --build "$before_dir/build" -j "$jobs" --target "$t" >> "$logs/before-build.log" 2>&1 \
      || log "  $t does not build at $sha: no before figure from it"
  done
fi

# --- the machine --------------------------------------------------------------
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
cores=$(nproc)
mem=$(awk '/MemTotal/ {printf "%.1f GB", $2 / 1048576}' /proc/meminfo)
cc=$(sed -n 's/^CMAKE_C_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
ccv=$("$cc" --version | head -1)
commit=$(git rev-parse --short=7 HEAD)$(git diff --quiet HEAD -- src include bench scripts CMakeLists.txt || echo "+changes")
{
  echo "cpu $cpu"
  echo "cores $cores"
  echo "mem $mem"
  echo "compiler $ccv"
  echo "blas $(readlink -f "$(ldconfig -p | awk '/libblas.so.3 / {print $NF; exit}')" 2> /dev/null || echo '?')"
  echo "commit $commit"
  echo "before ${before:+$sha}"
  echo "date $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "load_start $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "quick ${quick:-0}"
  echo "reps $reps"
  echo "records $records"
  echo "fig_reps $fig_reps"
  echo "steps $steps"
} > "$work/machine.txt"

# --- the measurements -----------------------------------------------------------
# bench program: its "#bench KEY VALUE" lines into the results
prog() { # SIDE BIN NAME ARGS...
  local side=$1 bin=$2 name=$3
  shift 3
  [ -x "$bin/$name" ] || return 0
  log "$side: $name $*"
  if ! WVBI_BENCH_REPS=$reps "$bin/$name" "$@" >> "$logs/$side-$name.log" 2>&1; then
    log "  $name failed (see $logs/$side-$name.log)"
    return 0
  fi
  awk -v s="$side" '/^#bench / {print s, $2, $3}' "$logs/$side-$name.log" >> "$res"
}

# the manifest's seconds {total, wind_factors, ...}: KEY -> value
manifest_s() { tr '\n' ' ' < "$1" | grep -o 'seconds: {[^}]*}' | grep -o "$2: [0-9.e+-]*" | awk '{print $2}'; }

# a timed CLI run: SIDE KEY TIMEFILE CMD...; puts KEY_wall_s and KEY_rss_mb
timed() {
  local side=$1 key=$2 tf=$3
  shift 3
  if ! /usr/bin/time -f '%e %M' -o "$tf" "$@" >> "$logs/$side-$key.log" 2>&1; then
    log "  $key failed (see $logs/$side-$key.log)"
    return 1
  fi
  read -r wall rss < "$tf"
  put "$side" "${key}_wall_s" "$wall"
  put "$side" "${key}_rss_mb" "$(awk -v k="$rss" 'BEGIN {printf "%.0f", k / 1024}')"
}

fig13_args() { # RECORDS
  echo "scenarios/queensferry-convoy.yaml --wind-speeds 0:25:5 --speeds-kmh 60:140:10 --roads perfect,A,B --records $1"
}

side_run() { # SIDE SRC BIN
  local side=$1 src=$2 bin=$3 d
  cd "$src"
  # the paper-scale vertical case; the 9-truck convoy; the pavement record
  prog "$side" "$bin" bench_step "$steps" "$reps"
  prog "$side" "$bin" bench_engine
  prog "$side" "$bin" bench_pavement
  # one wind record and the factors per U (the old bench_wind prints text only)
  if [ -x "$bin/bench_wind" ]; then
    log "$side: bench_wind x $reps"
    for _ in $(seq "$reps"); do
      "$bin/bench_wind" > "$work/wind.txt" 2>&1 || { log "  bench_wind failed"; break; }
      cat "$work/wind.txt" >> "$logs/$side-bench_wind.log"
      if grep -q '^#bench' "$work/wind.txt"; then
        awk -v s="$side" '/^#bench wind_(factors_s|record_s_median|points|frequencies) / {
          k = $2; sub(/_median$/, "", k); print s, k, $3 }' "$work/wind.txt" >> "$res"
      else
        awk -v s="$side" '/factorisation:/ {print s, "wind_factors_s", $2}
          /record: median/ {print s, "wind_record_s", $3}' "$work/wind.txt" >> "$res"
      fi
    done
  fi
  # the convoy scenario through the CLI: 1 record at 100 km/h
  log "$side: wvbi run convoy, 1 record x $reps"
  for r in $(seq "$reps"); do
    d=$work/$side-convoy-$r
    timed "$side" cli_convoy "$work/time" "$bin/wvbi" run scenarios/queensferry-convoy.yaml --records 1 \
      --speed-kmh 100 --out "$d" || break
    put "$side" cli_convoy_factors_s "$(manifest_s "$d/manifest.yaml" wind_factors)"
    put "$side" cli_convoy_analysis_s "$(awk -v a="$(manifest_s "$d/manifest.yaml" dynamics)" \
      -v b="$(manifest_s "$d/manifest.yaml" assessment)" 'BEGIN {print a + b}')"
    rm -rf "$d"
  done
  # a peak-hour record: SUMO live, 600 s, 1 record
  log "$side: wvbi run peak-hour, 1 record x $reps"
  for r in $(seq "$reps"); do
    timed "$side" peak "$work/time" "$bin/wvbi" run scenarios/peak-hour.yaml --records 1 --out "$work/$side-peak" \
      || break
    rm -rf "$work/$side-peak"
  done
  # the Fig. 13 workload, 2 threads and 2 MPI ranks (peak memory: the ranks' sum)
  # shellcheck disable=SC2046
  for r in $(seq "$fig_reps"); do
    log "$side: Fig. 13 workload, $records records, --threads 2 ($r/$fig_reps)"
    d=$work/$side-fig13-threads
    rm -rf "$d"
    timed "$side" fig13_threads "$work/time" "$bin/wvbi" sweep $(fig13_args "$records") --threads 2 --out "$d" \
      || break
    put "$side" fig13_threads_analysis_s "$(awk -v a="$(manifest_s "$d/manifest.yaml" dynamics)" \
      -v b="$(manifest_s "$d/manifest.yaml" assessment)" 'BEGIN {print a + b}')"
    put "$side" fig13_threads_factors_s "$(manifest_s "$d/manifest.yaml" wind_factors)"
    cp "$d/cases.csv" "$work/$side-cases.csv"
    put "$side" physics_version "$(sed -n 's/^physics_version: *//p' "$d/manifest.yaml" | head -1 | grep . || echo 1)"
  done
  if command -v mpirun > /dev/null; then
    for r in $(seq "$fig_reps"); do
      log "$side: Fig. 13 workload, $records records, mpirun -np 2 ($r/$fig_reps)"
      d=$work/$side-fig13-mpi
      rm -rf "$d" "$work"/rank.*
      local t0 t1
      t0=$(date +%s.%N)
      # shellcheck disable=SC2016,SC2046
      if ! mpirun --allow-run-as-root --oversubscribe -np 2 bash -c \
        'exec /usr/bin/time -f "%e %M" -o "$0/rank.$OMPI_COMM_WORLD_RANK" "$@"' "$work" \
        "$bin/wvbi" sweep $(fig13_args "$records") --out "$d" >> "$logs/$side-fig13_mpi.log" 2>&1; then
        log "  mpirun failed (see $logs/$side-fig13_mpi.log)"
        break
      fi
      t1=$(date +%s.%N)
      put "$side" fig13_mpi_wall_s "$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.2f", b - a}')"
      put "$side" fig13_mpi_rss_mb "$(awk '{s += $2} END {printf "%.0f", s / 1024}' "$work"/rank.*)"
      cp "$d/cases.csv" "$work/$side-cases-mpi.csv"
    done
  fi
  put "$side" fig13_analyses $((6 * 9 * 3 * records))
  cd "$root"
}

side_run after "$root" "$build"
if [ -n "$before" ]; then
  side_run before "$before_dir/src" "$before_dir/build"
fi

# --- comparisons ---------------------------------------------------------------
if [ -f "$work/after-cases.csv" ] && [ -f "$work/after-cases-mpi.csv" ]; then
  cmp -s "$work/after-cases.csv" "$work/after-cases-mpi.csv" && put after fig13_threads_mpi_same 1 \
    || put after fig13_threads_mpi_same 0
fi
if [ -f "$work/before-cases.csv" ] && [ -f "$work/after-cases.csv" ]; then
  "$py" bench/reldiff.py "$work/before-cases.csv" "$work/after-cases.csv" > "$work/reldiff.txt" || true
  cat "$work/reldiff.txt" >> "$logs/reldiff.log"
fi

echo "load_end $(cut -d' ' -f1-3 /proc/loadavg)" >> "$work/machine.txt"
echo "elapsed_s $(($(date +%s) - t_start))" >> "$work/machine.txt"
cp "$res" "$logs/results.txt"
cp "$work"/*cases*.csv "$logs/" 2> /dev/null || true
cp "$work/machine.txt" "$logs/machine.txt"
"$py" bench/bench_report.py "$work/machine.txt" "$res" "$work/reldiff.txt" > "$out"
log "wrote $out ($(($(date +%s) - t_start)) s); raw output in $logs"
exit 0
}
