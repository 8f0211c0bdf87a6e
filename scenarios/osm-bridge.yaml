# The queensferry-like deck in a network made from an OpenStreetMap extract
# (osm/bridge.osm, netconvert --osm-files: osm/make-network.sh): the bridge
# way in three edges a direction, two lanes each, mixed traffic both ways and
# from a side street. docs/traffic.md, "Bring your own SUMO scenario".
name: osm-bridge
bridge:
  model: queensferry-like
  deck:
    lanes_per_direction: 2         # the OSM way: lanes=4
    lane_width_m: 3.65             # netconvert --default.lanewidth 3.65
    median_width_m: 0              # one two-way way: no median
  axis:                            # from the bridge's edges: midway between the carriageways
    edges: ["201", "202", "203"]   # towards A2 (north), from A1
    reverse_edges: ["-203", "-202", "-201"]
wind:
  mean_speed_ms: 20
  duration_s: 600
pavement:
  road: A
traffic:
  kind: sumo
  sumocfg: osm/osm.sumocfg
vehicles:
  - {match: passenger, model: car}
  - {match: truck, model: truck12}
  - {match: bus, model: bus}
analysis:
  dt_s: 0.01
  duration_s: 600
  records: 2
