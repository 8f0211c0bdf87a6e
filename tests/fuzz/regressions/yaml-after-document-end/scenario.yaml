# The paper's convoy (9 trucks at 70 m, 100 km/h, kerb lane nearest the upwind parapet) driven by SUMO.
# Queensferry-like bridge, U = 20 m/s, road A. Keys: docs/scenario.md; SUMO: docs/traffic.md.
name: sumo-convoy
bridge:
  model: queensferry-like
  axis:                            # the deck in sumo-net/bridge.net.xml: A1 at the origin, A2 2643 m along +x
    points_m: [[0, 0], [2643, 0]]
    edges: [deck_f]                # towards A2
    reverse_edges: [deck_b]        # towards A1
wind:
  mean_speed_ms: 20
  duration_s: 600
pavement:
  road: A
...
traffic:
  kind: sumo
  sumocfg: sumo/convoy.sumocfg
# Only the truck is mapped: the road surface is synthesised for the wheel lines
# of the mapped models, so this scenario has the same road as the built-in convoy.
vehicles:
  - {match: truck_convoy, model: truck12}
analysis:
  dt_s: 0.01
  duration_s: 140
  records: 2
