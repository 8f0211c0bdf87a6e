#!/usr/bin/env bash
# The crops of third-party SUMO networks under data/networks/, made again from
# their sources (each folder's README.md says which, with its licence).
#   scripts/crop-networks.sh SUMO_SCENARIOS_CHECKOUT
# SUMO_SCENARIOS_CHECKOUT: a checkout of github.com/DLR-TS/sumo-scenarios at
# commit 629e34cb444db1c7c48c852760af7b4349248837. Writes
# data/networks/bad-hersfeld/peterstor.net.xml.gz with Debian's netconvert
# (SUMO 1.15); netconvert dates its output, so the bytes differ, not the network.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
in=${1:?usage: scripts/crop-networks.sh SUMO_SCENARIOS_CHECKOUT}/BadHersfeld/osm/osm_edited.net.xml.gz
[ -f "$in" ] || { echo "crop-networks: $in: no such file" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
netconvert -s "$in" --keep-edges.in-boundary 6700,7250,7650,8100 -o "$tmp/peterstor.net.xml"
gzip -9 -n -c "$tmp/peterstor.net.xml" > "$src/data/networks/bad-hersfeld/peterstor.net.xml.gz"
echo "crop-networks: wrote data/networks/bad-hersfeld/peterstor.net.xml.gz"
