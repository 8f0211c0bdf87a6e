# The paper's case study (queensferry-convoy.yaml) on the CalculiX model of the
# bridge: towers, piers, stays and bearings (data/bridges/queensferry/, made by
# scripts/make-ccx-bridge.py; docs/model.md, "The CalculiX model"). wvbi runs
# ccx on it the first time (about a minute on two cores) and keeps the run in
# its cache, keyed by the model's content: `make demo SCENARIO=scenarios/queensferry-fe.yaml`.
name: queensferry-fe
bridge:
  model: ccx
  ccx:
    inp: ../data/bridges/queensferry/queensferry.inp
    deck_set: DECK
    deck_mass_kg_m: 28000            # the model's own (its header): kinetic-energy shares
    deck_mass_moment_kgm2_m: 3.8e6
    min_deck_share: 0.05             # drops the tower and pier modes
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
