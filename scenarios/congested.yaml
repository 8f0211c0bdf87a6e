# Stop-and-go: 3600 vehicles per hour per direction against roadworks on both exit platforms.
# Queensferry-like bridge, U = 20 m/s, road A. Keys: docs/scenario.md; SUMO: docs/traffic.md.
name: congested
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
traffic:
  kind: sumo
  sumocfg: sumo/congested.sumocfg
vehicles:
  - {match: passenger, model: car}
  - {match: truck, model: truck12}
  - {match: bus, model: bus}
analysis:
  dt_s: 0.01
  duration_s: 600
  records: 2
