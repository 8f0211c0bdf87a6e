# A constant vertical force with no dynamics: for validation.
topology: moving-force
description: moving constant force of a 7500 kg vehicle
force_n: 73575
