<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22 13:00:26 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="n.nod.xml"/>
        <edge-files value="n.edg.xml"/>
    </input>

    <output>
        <output-file value="n.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="200.00,0.00" convBoundary="0.00,0.00,700.00,0.00" origBoundary="-200.00,0.00,500.00,0.00" projParameter="!"/>

    <edge id=":a1_0" function="internal">
        <lane id=":a1_0_0" index="0" speed="25.00" length="0.10" shape="200.00,4.80 200.00,4.80"/>
        <lane id=":a1_0_1" index="1" speed="25.00" length="0.10" shape="200.00,1.60 200.00,1.60"/>
    </edge>
    <edge id=":a1_2" function="internal">
        <lane id=":a1_2_0" index="0" speed="25.00" length="0.10" shape="200.00,-4.80 200.00,-4.80"/>
        <lane id=":a1_2_1" index="1" speed="25.00" length="0.10" shape="200.00,-1.60 200.00,-1.60"/>
    </edge>
    <edge id=":a2_0" function="internal">
        <lane id=":a2_0_0" index="0" speed="25.00" length="0.10" shape="500.00,4.80 500.00,4.80"/>
        <lane id=":a2_0_1" index="1" speed="25.00" length="0.10" shape="500.00,1.60 500.00,1.60"/>
    </edge>
    <edge id=":a2_2" function="internal">
        <lane id=":a2_2_0" index="0" speed="25.00" length="0.10" shape="500.00,-4.80 500.00,-4.80"/>
        <lane id=":a2_2_1" index="1" speed="25.00" length="0.10" shape="500.00,-1.60 500.00,-1.60"/>
    </edge>

    <edge id="app" from="w" to="a1" priority="-1">
        <lane id="app_0" index="0" speed="25.00" length="200.00" shape="0.00,-4.80 200.00,-4.80"/>
        <lane id="app_1" index="1" speed="25.00" length="200.00" shape="0.00,-1.60 200.00,-1.60"/>
    </edge>
    <edge id="app_b" from="a1" to="w" priority="-1">
        <lane id="app_b_0" index="0" speed="25.00" length="200.00" shape="200.00,4.80 0.00,4.80"/>
        <lane id="app_b_1" index="1" speed="25.00" length="200.00" shape="200.00,1.60 0.00,1.60"/>
    </edge>
    <edge id="deck" from="a1" to="a2" priority="-1">
        <lane id="deck_0" index="0" speed="25.00" length="300.00" shape="200.00,-4.80 500.00,-4.80"/>
        <lane id="deck_1" index="1" speed="25.00" length="300.00" shape="200.00,-1.60 500.00,-1.60"/>
    </edge>
    <edge id="deck_b" from="a2" to="a1" priority="-1">
        <lane id="deck_b_0" index="0" speed="25.00" length="300.00" shape="500.00,4.80 200.00,4.80"/>
        <lane id="deck_b_1" index="1" speed="25.00" length="300.00" shape="500.00,1.60 200.00,1.60"/>
    </edge>
    <edge id="exit" from="a2" to="e" priority="-1">
        <lane id="exit_0" index="0" speed="25.00" length="200.00" shape="500.00,-4.80 700.00,-4.80"/>
        <lane id="exit_1" index="1" speed="25.00" length="200.00" shape="500.00,-1.60 700.00,-1.60"/>
    </edge>
    <edge id="exit_b" from="e" to="a2" priority="-1">
        <lane id="exit_b_0" index="0" speed="25.00" length="200.00" shape="700.00,4.80 500.00,4.80"/>
        <lane id="exit_b_1" index="1" speed="25.00" length="200.00" shape="700.00,1.60 500.00,1.60"/>
    </edge>

    <junction id="a1" type="priority" x="200.00" y="0.00" incLanes="deck_b_0 deck_b_1 app_0 app_1" intLanes=":a1_0_0 :a1_0_1 :a1_2_0 :a1_2_1" shape="200.00,6.40 200.00,-6.40 200.00,6.40">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="a2" type="priority" x="500.00" y="0.00" incLanes="exit_b_0 exit_b_1 deck_0 deck_1" intLanes=":a2_0_0 :a2_0_1 :a2_2_0 :a2_2_1" shape="500.00,6.40 500.00,-6.40 500.00,6.40">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="e" type="dead_end" x="700.00" y="0.00" incLanes="exit_0 exit_1" intLanes="" shape="700.00,0.00 700.00,-6.40 700.00,0.00"/>
    <junction id="w" type="dead_end" x="0.00" y="0.00" incLanes="app_b_0 app_b_1" intLanes="" shape="0.00,0.00 0.00,6.40 0.00,0.00"/>

    <connection from="app" to="deck" fromLane="0" toLane="0" via=":a1_2_0" dir="s" state="M"/>
    <connection from="app" to="deck" fromLane="1" toLane="1" via=":a1_2_1" dir="s" state="M"/>
    <connection from="deck" to="exit" fromLane="0" toLane="0" via=":a2_2_0" dir="s" state="M"/>
    <connection from="deck" to="exit" fromLane="1" toLane="1" via=":a2_2_1" dir="s" state="M"/>
    <connection from="deck_b" to="app_b" fromLane="0" toLane="0" via=":a1_0_0" dir="s" state="M"/>
    <connection from="deck_b" to="app_b" fromLane="1" toLane="1" via=":a1_0_1" dir="s" state="M"/>
    <connection from="exit_b" to="deck_b" fromLane="0" toLane="0" via=":a2_0_0" dir="s" state="M"/>
    <connection from="exit_b" to="deck_b" fromLane="1" toLane="1" via=":a2_0_1" dir="s" state="M"/>

    <connection from=":a1_0" to="app_b" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a1_0" to="app_b" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":a1_2" to="deck" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a1_2" to="deck" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":a2_0" to="deck_b" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a2_0" to="deck_b" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":a2_2" to="exit" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a2_2" to="exit" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
