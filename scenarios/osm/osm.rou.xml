<?xml version="1.0" encoding="UTF-8"?>
<!-- Mixed traffic (85 % cars, 10 % trucks, 5 % buses) over the OSM example's
     bridge both ways, and from the side street; SUMO routes each flow from
     its first edge to its last. -->
<routes>
    <flow id="north" type="mixed" from="100" to="301" begin="0" end="3600" vehsPerHour="1200" departLane="best" departSpeed="max"/>
    <flow id="south" type="mixed" from="-301" to="-100" begin="0" end="3600" vehsPerHour="1200" departLane="best" departSpeed="max"/>
    <flow id="side_in" type="mixed" from="400" to="301" begin="0" end="3600" vehsPerHour="200" departSpeed="max"/>
    <flow id="side_out" type="mixed" from="-301" to="-400" begin="0" end="3600" vehsPerHour="200" departSpeed="max"/>
</routes>
