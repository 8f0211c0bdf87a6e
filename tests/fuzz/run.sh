#!/usr/bin/env bash
# Builds the fuzz tree (clang, ASan+UBSan, libFuzzer: the harnesses and the
# wvbi command) in BUILD/fuzz, then runs tests/fuzz/fuzz.py for SECONDS.
#   tests/fuzz/run.sh BUILD SRC SECONDS [fuzz.py options...]
# Exit 0 no finding, 1 a finding or a failed build.
set -u
build=$1; src=$(cd "$2" && pwd); seconds=$3; shift 3
tree="$build/fuzz"
for p in clang clang++ netconvert /usr/bin/python3; do
  command -v "$p" > /dev/null || { echo "FAIL: $p not found (scripts/install-deps.sh installs it)"; exit 1; }
done
# configured every time: the sources are globbed (a new file needs a new configure);
# binutils' ar, not llvm-ar that CMake prefers with clang when llvm-14 (only a
# Recommends of clang) happens to be installed: the same tools on every machine
# with SUMO (the shim is C++: clang++ too), LeakSanitizer told of libsumo's
# third-party leaks (tests/fuzz/lsan.supp)
CC=clang CXX=clang++ cmake -S "$src" -B "$tree" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-g -O1" \
  -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DWVBI_SANITIZE=ON -DCMAKE_AR="$(command -v ar)" -DCMAKE_RANLIB="$(command -v ranlib)" \
  -DWVBI_FUZZ=ON -DWVBI_SUMO=ON -DWVBI_MPI=OFF -DWVBI_OPENMP=OFF -DWVBI_BUILD_TESTS=OFF > "$tree.configure.log" 2>&1 \
  || { echo "FAIL: configure of the fuzz tree (clang, libclang-rt-14-dev):"; tail -20 "$tree.configure.log"; exit 1; }
cmake --build "$tree" -j 2 --target fuzz_all > "$tree.build.log" 2>&1 \
  || { echo "FAIL: build of the fuzz tree:"; grep -E "error|Error" "$tree.build.log" | head -20; exit 1; }
exec /usr/bin/python3 "$src/tests/fuzz/fuzz.py" --fuzz-build "$tree" --src "$src" --seconds "$seconds" "$@"
