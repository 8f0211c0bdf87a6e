# The evening peak hour (17:00-18:00) of an assumed 24-hour weekday profile (80 000 vehicles a day, 8 % HGV):
# the SUMO demand built from the counts with SUMO's routeSampler. Keys: docs/scenario.md; SUMO: docs/traffic.md.
name: counts-evening-peak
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
  sumocfg: sumo/counts.sumocfg
  counts:                          # demand from hourly counts per direction and class (docs/traffic.md)
    file: sumo/queensferry-24h.csv # an assumed 24-hour weekday profile
    hour: 17
vehicles:
  - {match: passenger, model: car}
  - {match: truck, model: truck12}
  - {match: bus, model: bus}
analysis:
  dt_s: 0.01
  duration_s: 600
  records: 2
