<?xml version="1.0" encoding="UTF-8"?>
<!-- Towards A2 on the other network: cars over the curved approach and cars
     joining from the on-ramp on the upstream platform; cars on the parallel
     and the lower road too (type mapped to no vehicle model). -->
<routes>
    <vType id="car" vClass="passenger" length="4.6" minGap="2.5" maxSpeed="41.7" accel="2.6" decel="4.5" sigma="0.5"/>
    <vType id="elsewhere" vClass="passenger" length="4.6" maxSpeed="20" sigma="0.5"/>
    <route id="through" edges="approach_in plat_w1 plat_w2 span1f span2f span3f plat_ef"/>
    <route id="joining" edges="slip plat_w2 span1f span2f span3f plat_ef"/>
    <route id="side_east" edges="side_e"/>
    <route id="low_north" edges="low_n"/>
    <flow id="app" type="car" route="through" begin="0" end="60" period="6" departLane="best" departSpeed="max"/>
    <flow id="ramp" type="car" route="joining" begin="0" end="60" period="7" departSpeed="max"/>
    <flow id="side" type="elsewhere" route="side_east" begin="0" end="60" period="4" departSpeed="max"/>
    <flow id="low" type="elsewhere" route="low_north" begin="0" end="60" period="3" departSpeed="max"/>
</routes>
