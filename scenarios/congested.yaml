# Stop-and-go: 3600 vehicles per hour per direction against roadworks on both exit platforms.
# Queensferry-like bridge, U = 20 m/s, road A. Keys: docs/scenario.md; SUMO: docs/traffic.md.
name: congested
bridge:
  model: queensferry-like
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
