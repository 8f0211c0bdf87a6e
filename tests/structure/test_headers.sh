#!/usr/bin/env bash
# Every public header compiles on its own and when included twice (C17,
# warnings as errors); wvbi/sweep_mpi.h with MPI's flags. None declares a
# libcyaml type: a program using the installed library needs no libcyaml
# headers (the YAML checker takes its schema untyped, wvbi/io.h).
set -u
src=$(cd "$1" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
# cyaml_in INCLUDE_DIR HEADER [FLAGS]: the header's declarations (comments
# dropped by the preprocessor) name something of libcyaml's
cyaml_in() {
  local inc=$1 h=$2; shift 2
  printf '#include "%s"\n' "$h" | cc -std=c17 -E -P -I "$inc" "$@" - 2> /dev/null | grep -q cyaml
}
for h in "$src"/include/wvbi/*.h; do
  name=wvbi/$(basename "$h")
  flags=""
  [ "$name" = wvbi/sweep_mpi.h ] && flags=$(pkg-config --cflags ompi-c 2>/dev/null)
  printf '#include "%s"\n#include "%s"\nint main(void) { return 0; }\n' "$name" "$name" > "$tmp/t.c"
  if ! cc -std=c17 -Wall -Wextra -Wpedantic -Werror -fsyntax-only -I "$src/include" $flags "$tmp/t.c" 2> "$tmp/err"; then
    echo "FAIL: $name does not compile on its own or twice:"; head -5 "$tmp/err"; fail=1
  fi
  cyaml_in "$src/include" "$name" $flags && { echo "FAIL: $name declares a libcyaml type (wvbi/io.h: untyped)"; fail=1; }
  n=$((n + 1))
done
# the check itself: a header whose guard closes early fails it
mkdir -p "$tmp/inc/wvbi"
printf '#ifndef X_H\n#define X_H\n#endif\nint x(void) { return 0; }\n' > "$tmp/inc/wvbi/x.h"
printf '#include "wvbi/x.h"\n#include "wvbi/x.h"\nint main(void) { return 0; }\n' > "$tmp/t.c"
cc -std=c17 -Wall -Werror -fsyntax-only -I "$tmp/inc" "$tmp/t.c" 2> /dev/null && { echo "FAIL: a doubly defined function went unnoticed"; fail=1; }
# and a header declaring a function of a libcyaml schema fails the other
printf '#ifndef Y_H\n#define Y_H\n/* cyaml in a comment is fine */\nstruct cyaml_schema_value;\nint y(const struct cyaml_schema_value *s);\n#endif\n' > "$tmp/inc/wvbi/y.h"
cyaml_in "$tmp/inc" wvbi/y.h || { echo "FAIL: a libcyaml type in a header went unnoticed"; fail=1; }
cyaml_in "$tmp/inc" wvbi/x.h && { echo "FAIL: a header without libcyaml was reported"; fail=1; }
[ $fail -eq 0 ] && echo "headers: ok, $n public headers stand alone, include twice and declare no libcyaml type"
exit $fail
