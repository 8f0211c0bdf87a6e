# The coach of bus.yaml with its passengers as a payload drawn per vehicle
# (docs/vehicles.md, "Variants"). ASSUMPTIONS: 75 kg a passenger, 35 and 70
# passengers, seated so that their centroid is 0.2 m above the empty coach's,
# spread as a block 10 x 2.4 x 1.2 m; shares 25 % near empty, 50 % half, 25 %
# full.
topology: twelve-dof
description: two-axle coach, 13 t empty (assumed parameters), with passenger variants
body_mass_kg: 10000
pitch_inertia_kgm2: 1.2e5
roll_inertia_kgm2: 2.0e4
front_wheel_mass_kg: 600
rear_wheel_mass_kg: 900
front_axle_m: 3.5
rear_axle_m: 2.5
half_track_m: 1.05
suspension_height_m: 0.8
wheel_height_m: 1.0
upper_vertical_stiffness_n_m: 280.0e3
upper_lateral_stiffness_n_m: 250.0e3
front_upper_damping_ns_m: 15.0e3
rear_upper_damping_ns_m: 15.0e3
tyre_vertical_stiffness_n_m: 1000.0e3
tyre_lateral_stiffness_n_m: 400.0e3
tyre_damping_ns_m: 1.0e3
reference_area_m2: 8.5
reference_height_m: 1.0
driver_ahead_m: 5.0
driver_across_m: 0.6
wheel_radius_m: 0.5
length_m: 12.0
aero: ../vehicle_aero/high-sided-lorry.csv
variants:
  - {name: empty, probability: 0.25}
  - {name: half, probability: 0.50, payload_kg: 2625, payload_height_m: 0.2, payload_length_m: 10.0,
     payload_width_m: 2.4, payload_depth_m: 1.2}
  - {name: full, probability: 0.25, payload_kg: 5250, payload_height_m: 0.2, payload_length_m: 10.0,
     payload_width_m: 2.4, payload_depth_m: 1.2}
