# 12-DOF rigid truck of the reference paper (Appendix A, Table 2, after Xu &
# Guo 2003), calibrated to the paper's Table 1 frequencies: the roll inertia is
# Table 2's 1349 kg m^2 / 4 and the lateral suspension sits 0.75 m below the
# centroid (docs/model.md, "Vehicles": with Table 2 read literally the two roll
# modes come out at 2.56 and 8.20 Hz instead of 2.86 and 14.51 Hz; see
# truck12-table2.yaml). The wheel lines stay at +-b = 1.1 m (LTR lever arm).
topology: twelve-dof
description: high-sided rigid truck, 7500 kg (paper Table 2, roll calibrated to Table 1)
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
