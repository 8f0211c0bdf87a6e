# The paper's case study: 9 trucks at 70 m in the kerb lane nearest the upwind
# parapet of the queensferry-like bridge, U = 20 m/s, road A. Keys: docs/scenario.md.
name: queensferry-convoy
bridge:
  model: queensferry-like
  damping_ratio: 0.005
  max_frequency_hz: 2.7
  deck:
    width_m: 39.8
    platform_upstream_m: 340
    platform_downstream_m: 340
    joint_length_m: 1.92
    lanes_per_direction: 3
    lane_width_m: 3.65
    sidewalk_eccentricities_m: [18.5, -18.5]
wind:
  mean_speed_ms: 20
  duration_s: 600
pavement:
  road: A
  correlation: isotropic
traffic:
  kind: convoy
  convoy:
    count: 9
    spacing_m: 70
    speed_kmh: 100
    lane: 0
    direction: backward
    model: truck12
analysis:
  dt_s: 0.01
  records: 2
  seed: 1
