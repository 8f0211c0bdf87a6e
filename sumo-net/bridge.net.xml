<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12 23:47:38 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="bridge.nod.xml"/>
        <edge-files value="bridge.edg.xml"/>
    </input>

    <output>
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

<net version="1.9" junctionCornerDetail="5" lefthand="true" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,-0.00" convBoundary="-340.00,0.00,2983.00,0.00" origBoundary="-340.00,0.00,2983.00,0.00" projParameter="!"/>

    <edge id="deck_b" from="A2" to="A1" priority="-1">
        <lane id="deck_b_0" index="0" speed="33.33" length="2643.00" width="3.65" shape="2643.00,-9.12 0.00,-9.12"/>
        <lane id="deck_b_1" index="1" speed="33.33" length="2643.00" width="3.65" shape="2643.00,-5.47 0.00,-5.47"/>
        <lane id="deck_b_2" index="2" speed="33.33" length="2643.00" width="3.65" shape="2643.00,-1.82 0.00,-1.82"/>
    </edge>
    <edge id="deck_f" from="A1" to="A2" priority="-1">
        <lane id="deck_f_0" index="0" speed="33.33" length="2643.00" width="3.65" shape="0.00,9.12 2643.00,9.12"/>
        <lane id="deck_f_1" index="1" speed="33.33" length="2643.00" width="3.65" shape="0.00,5.47 2643.00,5.47"/>
        <lane id="deck_f_2" index="2" speed="33.33" length="2643.00" width="3.65" shape="0.00,1.82 2643.00,1.82"/>
    </edge>
    <edge id="east_b" from="E" to="A2" priority="-1">
        <lane id="east_b_0" index="0" speed="33.33" length="340.00" width="3.65" shape="2983.00,-9.12 2643.00,-9.12"/>
        <lane id="east_b_1" index="1" speed="33.33" length="340.00" width="3.65" shape="2983.00,-5.47 2643.00,-5.47"/>
        <lane id="east_b_2" index="2" speed="33.33" length="340.00" width="3.65" shape="2983.00,-1.82 2643.00,-1.82"/>
    </edge>
    <edge id="east_f" from="A2" to="E" priority="-1">
        <lane id="east_f_0" index="0" speed="33.33" length="340.00" width="3.65" shape="2643.00,9.12 2983.00,9.12"/>
        <lane id="east_f_1" index="1" speed="33.33" length="340.00" width="3.65" shape="2643.00,5.47 2983.00,5.47"/>
        <lane id="east_f_2" index="2" speed="33.33" length="340.00" width="3.65" shape="2643.00,1.82 2983.00,1.82"/>
    </edge>
    <edge id="west_b" from="A1" to="W" priority="-1">
        <lane id="west_b_0" index="0" speed="33.33" length="340.00" width="3.65" shape="0.00,-9.12 -340.00,-9.12"/>
        <lane id="west_b_1" index="1" speed="33.33" length="340.00" width="3.65" shape="0.00,-5.47 -340.00,-5.47"/>
        <lane id="west_b_2" index="2" speed="33.33" length="340.00" width="3.65" shape="0.00,-1.82 -340.00,-1.82"/>
    </edge>
    <edge id="west_f" from="W" to="A1" priority="-1">
        <lane id="west_f_0" index="0" speed="33.33" length="340.00" width="3.65" shape="-340.00,9.12 0.00,9.12"/>
        <lane id="west_f_1" index="1" speed="33.33" length="340.00" width="3.65" shape="-340.00,5.47 0.00,5.47"/>
        <lane id="west_f_2" index="2" speed="33.33" length="340.00" width="3.65" shape="-340.00,1.82 0.00,1.82"/>
    </edge>

    <junction id="A1" type="priority" x="0.00" y="0.00" incLanes="deck_b_0 deck_b_1 deck_b_2 west_f_0 west_f_1 west_f_2" intLanes="" shape="0.00,-10.95 0.00,10.95 0.00,-10.95">
        <request index="0" response="000000" foes="000000"/>
        <request index="1" response="000000" foes="000000"/>
        <request index="2" response="000000" foes="000000"/>
        <request index="3" response="000000" foes="000000"/>
        <request index="4" response="000000" foes="000000"/>
        <request index="5" response="000000" foes="000000"/>
    </junction>
    <junction id="A2" type="priority" x="2643.00" y="0.00" incLanes="east_b_0 east_b_1 east_b_2 deck_f_0 deck_f_1 deck_f_2" intLanes="" shape="2643.00,-10.95 2643.00,10.95 2643.00,-10.95">
        <request index="0" response="000000" foes="000000"/>
        <request index="1" response="000000" foes="000000"/>
        <request index="2" response="000000" foes="000000"/>
        <request index="3" response="000000" foes="000000"/>
        <request index="4" response="000000" foes="000000"/>
        <request index="5" response="000000" foes="000000"/>
    </junction>
    <junction id="E" type="dead_end" x="2983.00" y="0.00" incLanes="east_f_0 east_f_1 east_f_2" intLanes="" shape="2983.00,-0.00 2983.00,10.95 2983.00,-0.00"/>
    <junction id="W" type="dead_end" x="-340.00" y="0.00" incLanes="west_b_0 west_b_1 west_b_2" intLanes="" shape="-340.00,-0.00 -340.00,-10.95 -340.00,-0.00"/>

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
