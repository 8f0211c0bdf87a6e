topology: twelve-dof
description: passenger car, 1.3 t (assumed parameters)
body_mass_kg: 1150
pitch_inertia_kgm2: 1800
roll_inertia_kgm2: 450
front_wheel_mass_kg: 40
rear_wheel_mass_kg: 35
front_axle_m: 1.1
