<?xml version="1.0" encoding="UTF-8"?>
<!-- heavy-goods: 900 vehicles per hour in each direction, type distribution 'heavy'
     (vtypes.add.xml), random lanes and speeds. -->
<routes>
    <flow id="fwd" type="heavy" route="forward" begin="0" end="3600" vehsPerHour="900" departLane="best" departSpeed="max"/>
    <flow id="bwd" type="heavy" route="backward" begin="0" end="3600" vehsPerHour="900" departLane="best" departSpeed="max"/>
</routes>
