#!/usr/bin/env bash
# scenarios/osm/bridge.net.xml from the OpenStreetMap extract bridge.osm
# (docs/traffic.md, "Bring your own SUMO scenario"): left-hand traffic, lanes
# of 3.65 m, netconvert's OSM defaults otherwise (internal links, UTM).
set -euo pipefail
cd "$(dirname "$0")"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
netconvert --osm-files bridge.osm --lefthand true --default.lanewidth 3.65 \
  --osm.all-attributes true \
  --output-file bridge.net.xml --no-warnings true
echo "wrote scenarios/osm/bridge.net.xml"
