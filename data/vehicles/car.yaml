# Passenger car with the 12-DOF topology. ASSUMPTION: no citable parameter
# set was found; these are plausible values for a 1.3 t saloon (body heave
# about 1.4 Hz, wheel hop about 12 Hz, typical of the vehicle dynamics
# literature). Replace with measured values when available.
topology: twelve-dof
description: passenger car, 1.3 t (assumed parameters)
body_mass_kg: 1150
pitch_inertia_kgm2: 1800
roll_inertia_kgm2: 450
front_wheel_mass_kg: 40
rear_wheel_mass_kg: 35
front_axle_m: 1.1
rear_axle_m: 1.5
half_track_m: 0.75
suspension_height_m: 0.3
wheel_height_m: 0.3
upper_vertical_stiffness_n_m: 22.0e3
upper_lateral_stiffness_n_m: 60.0e3
front_upper_damping_ns_m: 1.5e3
rear_upper_damping_ns_m: 1.3e3
tyre_vertical_stiffness_n_m: 200.0e3
tyre_lateral_stiffness_n_m: 150.0e3
tyre_damping_ns_m: 0.1e3
reference_area_m2: 2.2
reference_height_m: 1.0
driver_ahead_m: 0.3
driver_across_m: 0.4
wheel_radius_m: 0.31
length_m: 4.6
aero: ../vehicle_aero/car.csv
