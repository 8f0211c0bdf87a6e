# One sprung mass on a spring and damper with one contact: for validation and
# simple studies.
topology: quarter-car
description: quarter car (validation model)
mass_kg: 1000
stiffness_n_m: 100.0e3
damping_ns_m: 2.0e3
