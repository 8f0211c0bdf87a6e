<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22 12:30:14 by Eclipse SUMO netconvert Version 1.15.0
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
        <lane id=":a2_0_1" index="1" speed="25.00" l