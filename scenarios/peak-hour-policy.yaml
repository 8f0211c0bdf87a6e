# Peak hour under the wind management policy: above 15 m/s, 60 km/h on the deck and no trucks or buses.
# Queensferry-like bridge, U = 20 m/s, road A. Keys: docs/scenario.md; SUMO: docs/traffic.md.
name: peak-hour-policy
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
  sumocfg: sumo/peak-hour.sumocfg
  policy:
    wind_threshold_ms: 15
    deck_speed_limit_kmh: 60
    close_to: [truck, bus]
vehicles:
  - {match: passenger, model: car}
  - {match: truck, model: truck12}
  - {match: bus, model: bus}
analysis:
  dt_s: 0.01
  duration_s: 600
  records: 2
