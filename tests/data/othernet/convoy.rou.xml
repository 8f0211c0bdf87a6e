<?xml version="1.0" encoding="UTF-8"?>
<!-- The shipped convoy (scenarios/sumo/convoy.rou.xml) on the other network:
     9 trucks at 70 m and 100 km/h in the kerb lane towards A1, departing at
     the start of the east platform and leaving over the curved approach;
     meanwhile cars on the parallel road and on the road under the deck
     (their type is mapped to no vehicle model: analysed, they would stop the
     run). -->
<routes>
    <vType id="truck_convoy" vClass="truck" length="13.45" minGap="3.0" maxSpeed="27.77777777777778" accel="1.1" decel="4.0"
           sigma="0" speedFactor="1" speedDev="0" lcStrategic="0" lcCooperative="0" lcSpeedGain="0" lcKeepRight="0"/>
    <vType id="elsewhere" vClass="passenger" length="4.6" maxSpeed="20" sigma="0.5"/>
    <route id="backward" edges="plat_eb span3b span2b span1b plat_wb approach_out"/>
    <route id="side_east" edges="side_e"/>
    <route id="side_west" edges="side_w"/>
    <route id="low_north" edges="low_n"/>
    <route id="low_south" edges="low_s"/>
    <flow id="convoy" type="truck_convoy" route="backward" begin="0" period="2.52" number="9" departLane="0"
          departPos="6.725" departSpeed="27.77777777777778"/>
    <flow id="side_e" type="elsewhere" route="side_east" begin="0" end="140" period="4" departSpeed="max"/>
    <flow id="side_w" type="elsewhere" route="side_west" begin="0" end="140" period="5" departSpeed="max"/>
    <flow id="low_n" type="elsewhere" route="low_north" begin="0" end="140" period="3" departSpeed="max"/>
    <flow id="low_s" type="elsewhere" route="low_south" begin="1" end="140" period="3" departSpeed="max"/>
</routes>
