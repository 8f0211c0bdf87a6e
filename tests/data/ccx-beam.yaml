# A small CalculiX beam (ccx-beam.inp, 12 modes, solved in about a second) for
# the tests of bridge.model: ccx (cli_ccx_bridge, cli_children).
bridge:
  model: ccx
  max_frequency_hz: 30
  ccx: {inp: ccx-beam.inp, deck_mass_kg_m: 1048.2, deck_mass_moment_kgm2_m: 351.7}
  deck: {width_m: 4, platform_upstream_m: 20, platform_downstream_m: 20, lanes_per_direction: 1, lane_width_m: 2, median_width_m: 0,
         sidewalk_eccentricities_m: [1.7, -1.7]}
wind: {duration_s: 120}
traffic: {kind: convoy, convoy: {count: 1, model: moving_force}}
