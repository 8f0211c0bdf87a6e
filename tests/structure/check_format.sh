#!/usr/bin/env bash
# The C and C++ sources are as .clang-format writes them (issue 27).
#   check_format.sh SOURCE_DIR          exit 1 naming every file that differs
#   check_format.sh SOURCE_DIR --apply  rewrite them (make format)
# clang-format 14 (Debian 12's clang-format-14, scripts/install-deps.sh):
# another version formats some constructs otherwise, so it is the one used.
set -u
src=$(cd "$1" && pwd)
cf=${CLANG_FORMAT:-clang-format-14}
command -v "$cf" >/dev/null || { echo "FAIL: $cf not found (scripts/install-deps.sh installs clang-format-14)"; exit 1; }
cd "$src" || exit 1
files() { # the repository's C and C++ sources: git's list, else the folders that hold them
  if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git -C "$src" ls-files -- '*.c' '*.h' '*.cpp'
  else
    find src include tests bench tools \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \) -print | sort
  fi
}
if [ "${2:-}" = "--apply" ]; then
  files | xargs -r "$cf" -i --style=file
  echo "format: $(files | wc -l) files written by $("$cf" --version | head -1)"
  exit 0
fi
bad=()
while IFS= read -r f; do
  [ -f "$f" ] || continue
  "$cf" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(files)
if [ ${#bad[@]} -gt 0 ]; then
  for f in "${bad[@]}"; do
    n=$("$cf" --style=file "$f" | diff "$f" - | grep -c '^[<>]')
    echo "FAIL: $f: not as .clang-format writes it ($n lines differ; make format rewrites it)"
  done
  exit 1
fi
echo "format: ok, $(files | wc -l) files as .clang-format writes them"
