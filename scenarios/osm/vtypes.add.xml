<?xml version="1.0" encoding="UTF-8"?>
<!-- Vehicle types of the OSM example (those of ../sumo/vtypes.add.xml, without its routes). Lengths match the wvbi vehicle
     models (data/vehicles/); speeds are drawn per vehicle from speedFactor
     (a normal distribution around the limit, truncated). -->
<additional>
    <vType id="car" vClass="passenger" length="4.6" minGap="2.5" maxSpeed="41.7" accel="2.6" decel="4.5" sigma="0.5"
           speedFactor="normc(1.05,0.10,0.70,1.30)"/>
    <vType id="truck" vClass="truck" length="13.45" minGap="3.0" maxSpeed="25.0" accel="1.1" decel="4.0" sigma="0.5"
           speedFactor="normc(1.00,0.05,0.85,1.10)"/>
    <vType id="bus" vClass="bus" length="12.0" minGap="3.0" maxSpeed="27.8" accel="1.2" decel="4.0" sigma="0.5"
           speedFactor="normc(1.00,0.05,0.85,1.10)"/>
    <vTypeDistribution id="mixed">
        <vType id="mixed_car" vClass="passenger" length="4.6" minGap="2.5" maxSpeed="41.7" accel="2.6" decel="4.5" sigma="0.5"
               speedFactor="normc(1.05,0.10,0.70,1.30)" probability="0.85"/>
        <vType id="mixed_truck" vClass="truck" length="13.45" minGap="3.0" maxSpeed="25.0" accel="1.1" decel="4.0" sigma="0.5"
               speedFactor="normc(1.00,0.05,0.85,1.10)" probability="0.10"/>
        <vType id="mixed_bus" vClass="bus" length="12.0" minGap="3.0" maxSpeed="27.8" accel="1.2" decel="4.0" sigma="0.5"
               speedFactor="normc(1.00,0.05,0.85,1.10)" probability="0.05"/>
    </vTypeDistribution>
    <vTypeDistribution id="heavy">
        <vType id="heavy_car" vClass="passenger" length="4.6" minGap="2.5" maxSpeed="41.7" accel="2.6" decel="4.5" sigma="0.5"
               speedFactor="normc(1.05,0.10,0.70,1.30)" probability="0.45"/>
        <vType id="heavy_truck" vClass="truck" length="13.45" minGap="3.0" maxSpeed="25.0" accel="1.1" decel="4.0" sigma="0.5"
               speedFactor="normc(1.00,0.05,0.85,1.10)" probability="0.45"/>
        <vType id="heavy_bus" vClass="bus" length="12.0" minGap="3.0" maxSpeed="27.8" accel="1.2" decel="4.0" sigma="0.5"
               speedFactor="normc(1.00,0.05,0.85,1.10)" probability="0.10"/>
    </vTypeDistribution>
</additional>
