# A small deck for fast CLI tests: 300 m, three supports, short platforms.
name: small-net
bridge:
  axis:
    points_m: [[0, 0], [300, 0]]
    edges: [deck]
    reverse_edges: [deck_b]
  model: fe
  max_frequency_hz: 3.0
  fe:
    length_m: 300
    element_length_m: 10
    mass_kg_m: 18000
    mass_moment_kgm2_m: 1.5e6
    ei_vertical_nm2: 4.0e11
    ei_lateral_nm2: 8.0e12
    gj_nm2: 3.0e11
    supports:
      - {name: A1, x_m: 0, lateral: fixed, vertical: fixed, torsion: fixed}
      - {name: P1, x_m: 150, lateral: fixed, vertical: fixed, torsion: fixed}
      - {name: A2, x_m: 300, lateral: fixed, vertical: fixed, torsion: fixed}
  deck:
    width_m: 30
    platform_upstream_m: 50
    platform_downstream_m: 50
    lanes_per_direction: 2
    sidewalk_eccentricities_m: [13.5, -13.5]
wind:
  mean_speed_ms: 15
  duration_s: 120
pavement:
  road: B
traffic:
  kind: sumo
  sumocfg: c.sumocfg
vehicles:
  - {match: car_t, model: car}
analysis:
  duration_s: 40
