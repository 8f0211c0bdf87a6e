#!/usr/bin/env bash
# Generates sumo-net/bridge.net.xml from the plain XML sources with netconvert:
# coordinates kept, no internal links (they shift positions by ~0.1 m),
# left-hand traffic, 4 decimals (0.1 mm: lane centres exactly at the deck's
# eccentricities; netconvert's default 2 rounds 4.825 to 4.82). The generated
# file is committed so users can open it in netedit or sumo-gui.
set -euo pipefail
cd "$(dirname "$0")/../sumo-net"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
netconvert --node-files bridge.nod.xml --edge-files bridge.edg.xml \
  --lefthand true --no-internal-links true --offset.disable-normalization true \
  --no-turnarounds true --precision 4 --output-file bridge.net.xml --no-warnings true
echo "wrote sumo-net/bridge.net.xml"
