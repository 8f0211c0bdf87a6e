# The paper's 12-DOF high-sided rigid truck (truck12.yaml) as the UNLADEN
# vehicle of an 18-tonne rigid, with payload variants drawn per vehicle
# (docs/vehicles.md, "Variants"). ASSUMPTIONS: 7.5 t unladen and 10.5 t
# payload at full load (an 18 t gross rigid); the load floor 1.2 m and the
# unladen body's centroid 1.3 m above the road, so a load block of depth d
# has its centroid d/2 - 0.1 m above the body's; shares 30 % empty (of the
# order of the empty running reported in road freight statistics), 35 % part,
# 25 % full, and 10 % empty flatbeds (no box: side area 4.5 m2 against 10.5).
topology: twelve-dof
description: high-sided rigid truck, 7500 kg unladen (paper Table 2, roll calibrated to Table 1), with payload variants
body_mass_kg: 4480
pitch_inertia_kgm2: 5516
roll_inertia_kgm2: 337.25
front_wheel_mass_kg: 800
rear_wheel_mass_kg: 710
front_axle_m: 3.0
rear_axle_m: 5.0
half_track_m: 1.1
suspension_height_m: 0.75
wheel_height_m: 1.5
upper_vertical_stiffness_n_m: 399.0e3
upper_lateral_stiffness_n_m: 299.0e3
front_upper_damping_ns_m: 23.21e3
rear_upper_damping_ns_m: 5.18e3
tyre_vertical_stiffness_n_m: 351.0e3
tyre_lateral_stiffness_n_m: 121.0e3
tyre_damping_ns_m: 0.8e3
reference_area_m2: 10.5
reference_height_m: 1.0
driver_ahead_m: 3.0
driver_across_m: 0.8
wheel_radius_m: 0.5
length_m: 13.45
aero: ../vehicle_aero/high-sided-lorry.csv
variants:
  - {name: empty, probability: 0.30}
  - {name: part, probability: 0.35, payload_kg: 5000, payload_height_m: 0.4, payload_length_m: 6.5,
     payload_width_m: 2.4, payload_depth_m: 1.0}
  - {name: full, probability: 0.25, payload_kg: 10500, payload_height_m: 1.0, payload_length_m: 6.5,
     payload_width_m: 2.4, payload_depth_m: 2.2}
  - {name: flatbed, probability: 0.10, reference_area_m2: 4.5}
