#!/usr/bin/env bash
# "The same bytes": a fixed set of wvbi cases run with two builds, and every
# CSV they write compared (docs/design.md, "The same bytes").
#   scripts/baselines.sh [BEFORE=COMMIT] [AFTER=COMMIT] [CASES=a,b,...] [KEEP=1]
#   BEFORE  the commit to compare against (default: the parent of HEAD), built
#           in a git worktree under ${TMPDIR:-/tmp}/wvbi-baselines-SHA (kept:
#           a commit's build does not change, the next run reuses it)
#   AFTER   a commit built the same way (default: this working tree, built in
#           $BUILD, default build, uncommitted changes included)
#           Either may also name a wvbi program, run in this source tree.
#   CASES   a comma-separated subset of the cases below (default: all)
#   KEEP=1  keep the two sides' results (printed at the end)
# The names may also be given as environment variables. For each case and
# file it prints: identical, or the largest relative difference (column, row,
# the two values; bench/reldiff.py, floor 1e-12) and how many rows changed,
# or why the two cannot be compared. Exit 0: every file identical; 1: some
# differ; 2: a build or a case failed.
set -uo pipefail
{ # read whole before it runs
cd "$(dirname "$0")/.."
root=$PWD
for a in "$@"; do
  case $a in
    BEFORE=* | AFTER=* | CASES=* | KEEP=* | BUILD=*) export "${a?}" ;;
    -h | --help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "usage: scripts/baselines.sh [BEFORE=COMMIT] [AFTER=COMMIT] [CASES=a,b,...] [KEEP=1]" >&2; exit 2 ;;
  esac
done
before=${BEFORE:-HEAD^}
after=${AFTER:-}
build=${BUILD:-build}
jobs=${JOBS:-$(nproc 2> /dev/null || echo 2)}
py=/usr/bin/python3
[ -x "$py" ] || py=python3
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
log() { echo "baselines [$(date +%H:%M:%S)] $*" >&2; }

# The cases: NAME|COMMAND (ARGS of wvbi, run in the source folder of the side,
# OUT the case's folder). Convoy runs and sweeps over roads, the short deck
# with wheel radii and correlations, SUMO free flow and peak hour, convoy and
# SUMO in one sweep (the first command of docs/sweep.md, fewer axes; one
# thread: before issue 25 two crashed, and the bytes do not depend on the
# thread count, tests/cli/test_sumo_matrix.sh), the FE scenario (its CalculiX
# modes cached by content: wvbi_bridge_ccx_run).
cases=(
  "convoy-run|run scenarios/queensferry-convoy.yaml --records 2 --speed-kmh 60:140:40 --out OUT"
  "convoy-sweep|sweep scenarios/queensferry-convoy.yaml --wind-speeds 0,20 --speeds-kmh 80,120 --roads perfect,A,B --records 2 --threads 2 --out OUT"
  "short-deck-options|sweep tests/data/short-deck.yaml --wind-speeds 15 --speeds-kmh 70 --correlations isotropic,full,none --wheel-radius 0,0.3 --records 2 --threads 2 --out OUT"
  "free-flow|run scenarios/free-flow.yaml --records 1 --out OUT"
  "peak-hour|run scenarios/peak-hour.yaml --records 1 --out OUT"
  "mixed-sweep|sweep scenarios/queensferry-convoy.yaml scenarios/peak-hour.yaml --wind-speeds 10,20 --speeds-kmh 100 --records 1 --threads 1 --out OUT"
  "fe|run scenarios/queensferry-fe.yaml --records 1 --speed-kmh 100 --out OUT"
)
selected() { [ -z "${CASES:-}" ] || [[ ",$CASES," == *",$1,"* ]]; }
names=" ${cases[*]%%|*} "
cases_asked=${CASES:-}
for c in ${cases_asked//,/ }; do
  [[ $names == *" $c "* ]] || { echo "baselines: CASES: no case '$c' (cases:$names)" >&2; exit 2; }
done

# --- the builds -----------------------------------------------------------------
build_commit() { # COMMIT -> prints the folder with src/ and build/wvbi
  local sha dir
  sha=$(git rev-parse --short=10 "$1^{commit}") || return 1
  dir=${TMPDIR:-/tmp}/wvbi-baselines-$sha
  if [ ! -x "$dir/build/wvbi" ]; then
    log "building $sha in $dir (a worktree)"
    mkdir -p "$dir"
    [ -d "$dir/src" ] || git worktree add --detach "$dir/src" "$sha" > "$dir/worktree.log" 2>&1 || { cat "$dir/worktree.log" >&2; return 1; }
    { cmake -S "$dir/src" -B "$dir/build" -DCMAKE_BUILD_TYPE=Release && cmake --build "$dir/build" -j "$jobs" --target wvbi; } \
      > "$dir/build.log" 2>&1 || { tail -20 "$dir/build.log" >&2; return 1; }
  fi
  echo "$dir"
}
sides=(before after)
declare -A bin srcdir label
side_of() { # SIDE COMMIT|PROGRAM: a wvbi program (run in this source tree) or a commit built in a worktree
  if [ -f "$2" ] && [ -x "$2" ]; then
    bin[$1]=$(readlink -f "$2"); srcdir[$1]=$root; label[$1]=$2
  else
    local d
    d=$(build_commit "$2") || { log "cannot build $2"; exit 2; }
    bin[$1]=$d/build/wvbi; srcdir[$1]=$d/src; label[$1]=$(git rev-parse --short=7 "$2^{commit}")
  fi
}
side_of before "$before"
if [ -n "$after" ]; then
  side_of after "$after"
else
  log "building this working tree in $build"
  mkdir -p "$build"
  { cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release && cmake --build "$build" -j "$jobs" --target wvbi; } \
    > "$build/baselines-build.log" 2>&1 || { tail -20 "$build/baselines-build.log" >&2; exit 2; }
  bin[after]=$(cd "$build" && pwd)/wvbi; srcdir[after]=$root
  label[after]=$(git rev-parse --short=7 HEAD)$(git diff --quiet HEAD || echo "+changes")
fi

# --- the cases -------------------------------------------------------------------
work=$(mktemp -d "${TMPDIR:-/tmp}/wvbi-baselines-results.XXXXXX")
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
failed=0
for c in "${cases[@]}"; do
  name=${c%%|*}; cmd=${c#*|}
  selected "$name" || continue
  for side in "${sides[@]}"; do
    out=$work/$side/$name
    mkdir -p "$work/$side"
    log "${label[$side]}: wvbi ${cmd//OUT/$out}"
    # shellcheck disable=SC2086 # the case's words
    (cd "${srcdir[$side]}" && "${bin[$side]}" ${cmd//OUT/$out}) > "$work/$side/$name.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
      log "  exit $rc (${label[$side]}: $work/$side/$name.log)"; grep -v '^Warning: empty' "$work/$side/$name.log" | tail -3 >&2
      failed=1
    fi
  done
done

# --- the comparison ----------------------------------------------------------------
# A case folder's name ends in its content key (sweep_case_keys), which holds
# the physics version: files are matched without it.
csvs() { (cd "$1" 2> /dev/null && find . -name '*.csv' | sed 's|^\./||' | sort); }
strip_key() { sed 's|_[0-9a-f]\{32\}/|/|'; }
n_same=0; n_diff=0; n_one=0
printf '\n%s against %s\n' "${label[after]}" "${label[before]}"
for c in "${cases[@]}"; do
  name=${c%%|*}
  selected "$name" || continue
  a=$work/before/$name; b=$work/after/$name
  declare -A pa=() pb=()
  while read -r f; do [ -n "$f" ] && pa[$(strip_key <<< "$f")]=$f; done < <(csvs "$a")
  while read -r f; do [ -n "$f" ] && pb[$(strip_key <<< "$f")]=$f; done < <(csvs "$b")
  same_analyses=0
  for k in $(printf '%s\n' "${!pa[@]}" "${!pb[@]}" | sort -u); do
    shown="$name/$k"
    if [ -z "${pa[$k]:-}" ] || [ -z "${pb[$k]:-}" ]; then
      printf '  %-64s only in %s\n' "$shown" "$([ -z "${pa[$k]:-}" ] && echo "${label[after]}" || echo "${label[before]}")"
      n_one=$((n_one + 1)); continue
    fi
    if cmp -s "$a/${pa[$k]}" "$b/${pb[$k]}"; then
      n_same=$((n_same + 1))
      # an analysis's own files, identical, are counted; the tables are listed
      if [[ $k == cases/* ]]; then same_analyses=$((same_analyses + 1)); else printf '  %-64s identical\n' "$shown"; fi
      continue
    fi
    n_diff=$((n_diff + 1))
    r=$("$py" bench/reldiff.py "$a/${pa[$k]}" "$b/${pb[$k]}" 1e-12 0)
    field() { sed -n "s/.*\\b$1=\\([^ ]*\\).*/\\1/p" <<< "$r"; }
    if [[ $r == error=* ]]; then
      printf '  %-64s differs: %s\n' "$shown" "$r"
    else
      printf '  %-64s max_rel %s (%s, row %s: %s / %s), changed rows %s of %s\n' "$shown" "$(field max_rel)" \
        "$(field column)" "$(field row)" "$(field a)" "$(field b)" "$(field over_tol_rows)" "$(field rows)"
    fi
  done
  [ $same_analyses -gt 0 ] && printf '  %-64s %d files identical\n' "$name/cases/*/r*.csv" "$same_analyses"
  unset pa pb
done
printf '\n%d files identical, %d differ, %d only in one side%s\n' "$n_same" "$n_diff" "$n_one" \
  "$([ $failed -ne 0 ] && echo '; some cases failed (above)')"
[ -n "${KEEP:-}" ] && echo "results kept in $work"
[ $failed -ne 0 ] && exit 2
[ $((n_diff + n_one)) -ne 0 ] && exit 1
exit 0
}
