#!/usr/bin/env bash
# Builds other.net.xml from the plain sources that make.py writes (run by
# tests/cli/test_network.sh into its scratch folder: OUT).
set -euo pipefail
out=${1:-.}
here=$(cd "$(dirname "$0")" && pwd)
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
(cd "$out" && /usr/bin/python3 "$here/make.py")
# No internal links: netconvert gives a straight junction's internal lanes
# 0.1 m of length and none of geometry, which would delay every vehicle by
# 0.1 m per junction against the shipped corridor (docs/traffic.md).
netconvert --node-files "$out/other.nod.xml" --edge-files "$out/other.edg.xml" --lefthand true \
  --no-internal-links true --offset.disable-normalization true --no-turnarounds true --precision 4 \
  --output-file "$out/other.net.xml" --no-warnings true "${@:2}" > /dev/null
