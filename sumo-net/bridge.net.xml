<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 14:29:57 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="bridge.nod.xml"/>
        <edge-files value="bridge.edg.xml"/>
    </input>

    <output>
        <precision value="4"/>
        <output-file value="bridge.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
        <lefthand value="true"/>
    </processing>

    <junctions>
        <no-internal-links value="true"/>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" lefthand="true" limitTurnSpeed="5.5000" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.0000,-0.0000" convBoundary="-340.0000,-3.0000,2983.0000,3.0000" origBoundary="-340.0000,-3.0000,2983.0000,3.0000" projParameter="!"/>

    <edge id="deck_b" from="A2_b" to="A1_b" priority="-1">
        <lane id="deck_b_0" index="0" speed="33.3300" length="2643.0000" width="3.6500" shape="2643.0000,-12.1250 0.0000,-12.1250"/>
        <lane id="deck_b_1" index="1" speed="33.3300" length="2643.0000" width="3.6500" shape="2643.0000,-8.4750 0.0000,-8.4750"/>
        <lane id="deck_b_2" index="2" speed="33.3300" length="2643.0000" width="3.6500" shape="2643.0000,-4.8250 0.0000,-4.8250"/>
    </edge>
    <edge id="deck_f" from="A1_f" to="A2_f" priority="-1">
        <lane id="deck_f_0" index="0" speed="33.3300" length="2643.0000" width="3.6500" shape="0.0000,12.1250 2643.0000,12.1250"/>
        <lane id="deck_f_1" index="1" speed="33.3300" length="2643.0000" width="3.6500" shape="0.0000,8.4750 2643.0000,8.4750"/>
        <lane id="deck_f_2" index="2" speed="33.3300" length="2643.0000" width="3.6500" shape="0.0000,4.8250 2643.0000,4.8250"/>
    </edge>
    <edge id="east_b" from="E_b" to="A2_b" priority="-1">
        <lane id="east_b_0" index="0" speed="33.3300" length="340.0000" width="3.6500" shape="2983.0000,-12.1250 2643.0000,-12.1250"/>
        <lane id="east_b_1" index="1" speed="33.3300" length="340.0000" width="3.6500" shape="2983.0000,-8.4750 2643.0000,-8.4750"/>
        <lane id="east_b_2" index="2" speed="33.3300" length="340.0000" width="3.6500" shape="2983.0000,-4.8250 2643.0000,-4.8250"/>
    </edge>
    <edge id="east_f" from="A2_f" to="E_f" priority="-1">
        <lane id="east_f_0" index="0" speed="33.3300" length="340.0000" width="3.6500" shape="2643.0000,12.1250 2983.0000,12.1250"/>
        <lane id="east_f_1" index="1" speed="33.3300" length="340.0000" width="3.6500" shape="2643.0000,8.4750 2983.0000,8.4750"/>
        <lane id="east_f_2" index="2" speed="33.3300" length="340.0000" width="3.6500" shape="2643.0000,4.8250 2983.0000,4.8250"/>
    </edge>
    <edge id="west_b" from="A1_b" to="W_b" priority="-1">
        <lane id="west_b_0" index="0" speed="33.3300" length="340.0000" width="3.6500" shape="0.0000,-12.1250 -340.0000,-12.1250"/>
        <lane id="west_b_1" index="1" speed="33.3300" length="340.0000" width="3.6500" shape="0.0000,-8.4750 -340.0000,-8.4750"/>
        <lane id="west_b_2" index="2" speed="33.3300" length="340.0000" width="3.6500" shape="0.0000,-4.8250 -340.0000,-4.8250"/>
    </edge>
    <edge id="west_f" from="W_f" to="A1_f" priority="-1">
        <lane id="west_f_0" index="0" speed="33.3300" length="340.0000" width="3.6500" shape="-340.0000,12.1250 0.0000,12.1250"/>
        <lane id="west_f_1" index="1" speed="33.3300" length="340.0000" width="3.6500" shape="-340.0000,8.4750 0.0000,8.4750"/>
        <lane id="west_f_2" index="2" speed="33.3300" length="340.0000" width="3.6500" shape="-340.0000,4.8250 0.0000,4.8250"/>
    </edge>

    <junction id="A1_b" type="priority" x="0.0000" y="-3.0000" incLanes="deck_b_0 deck_b_1 deck_b_2" intLanes="" shape="0.0000,-13.9500 0.0000,-3.0000 0.0000,-13.9500">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="000" foes="000"/>
    </junction>
    <junction id="A1_f" type="priority" x="0.0000" y="3.0000" incLanes="west_f_0 west_f_1 west_f_2" intLanes="" shape="0.0000,3.0000 0.0000,13.9500 0.0000,3.0000">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="000" foes="000"/>
    </junction>
    <junction id="A2_b" type="priority" x="2643.0000" y="-3.0000" incLanes="east_b_0 east_b_1 east_b_2" intLanes="" shape="2643.0000,-13.9500 2643.0000,-3.0000 2643.0000,-13.9500">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="000" foes="000"/>
    </junction>
    <junction id="A2_f" type="priority" x="2643.0000" y="3.0000" incLanes="deck_f_0 deck_f_1 deck_f_2" intLanes="" shape="2643.0000,3.0000 2643.0000,13.9500 2643.0000,3.0000">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="000" foes="000"/>
    </junction>
    <junction id="E_b" type="dead_end" x="2983.0000" y="-3.0000" incLanes="" intLanes="" shape="2983.0000,-3.0000 2983.0000,-13.9500"/>
    <junction id="E_f" type="dead_end" x="2983.0000" y="3.0000" incLanes="east_f_0 east_f_1 east_f_2" intLanes="" shape="2983.0000,13.9500 2983.0000,3.0000"/>
    <junction id="W_b" type="dead_end" x="-340.0000" y="-3.0000" incLanes="west_b_0 west_b_1 west_b_2" intLanes="" shape="-340.0000,-13.9500 -340.0000,-3.0000"/>
    <junction id="W_f" type="dead_end" x="-340.0000" y="3.0000" incLanes="" intLanes="" shape="-340.0000,3.0000 -340.0000,13.9500"/>

    <connection from="deck_b" to="west_b" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="deck_b" to="west_b" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="deck_b" to="west_b" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="deck_f" to="east_f" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="deck_f" to="east_f" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="deck_f" to="east_f" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="east_b" to="deck_b" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="east_b" to="deck_b" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="east_b" to="deck_b" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="west_f" to="deck_f" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="west_f" to="deck_f" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="west_f" to="deck_f" fromLane="2" toLane="2" dir="s" state="M"/>

</net>
