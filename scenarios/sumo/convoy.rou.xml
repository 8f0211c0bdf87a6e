<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's convoy through SUMO: 9 trucks at 70 m and 100 km/h in the kerb
     lane of the backward direction (nearest the upwind parapet), no
     randomness, no lane changes. Departure every 70 / 27.7778 = 2.52 s with the
     centroid at the start of the road (departPos = length / 2). -->
<routes>
    <vType id="truck_convoy" vClass="truck" length="13.45" minGap="3.0" maxSpeed="27.77777777777778" accel="1.1" decel="4.0"
           sigma="0" speedFactor="1" speedDev="0" lcStrategic="0" lcCooperative="0" lcSpeedGain="0" lcKeepRight="0"/>
    <flow id="convoy" type="truck_convoy" route="backward" begin="0" period="2.52" number="9" departLane="0"
          departPos="6.725" departSpeed="27.77777777777778"/>
</routes>
