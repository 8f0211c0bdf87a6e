<?xml version="1.0" encoding="UTF-8"?>
<!-- free-flow: 600 vehicles per hour in each direction, type distribution 'mixed'
     (vtypes.add.xml), random lanes and speeds. -->
<routes>
    <flow id="fwd" type="mixed" route="forward" begin="0" end="3600" vehsPerHour="600" departLane="best" departSpeed="max"/>
    <flow id="bwd" type="mixed" route="backward" begin="0" end="3600" vehsPerHour="600" departLane="best" departSpeed="max"/>
</routes>
