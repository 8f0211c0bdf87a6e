# Two-axle coach with the 12-DOF topology. ASSUMPTION: no citable parameter
# set was found; plausible values for a 13 t, 12 m coach (body heave about
# 1.6 Hz). Replace with measured values when available.
topology: twelve-dof
description: two-axle coach, 13 t (assumed parameters)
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
