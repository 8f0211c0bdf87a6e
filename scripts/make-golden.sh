#!/usr/bin/env bash
# Regenerates tests/golden (the results of a small sweep and the physics version
# that made them) after a deliberate change of the physics, once
# WVBI_PHYSICS_VERSION in include/wvbi/core.h has been bumped.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
cmake --build "$build" -j 2 --target wvbi > /dev/null
tests/golden/test_golden.sh "$build/wvbi" . --write
