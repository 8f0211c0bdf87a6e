<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 15:03:29 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <osm-files value="bridge.osm"/>
    </input>

    <output>
        <output-file value="bridge.net.xml"/>
    </output>

    <projection>
        <proj.utm value="true"/>
    </projection>

    <processing>
        <lefthand value="true"/>
    </processing>

    <building_defaults>
        <default.lanewidth value="3.65"/>
    </building_defaults>

    <formats>
        <osm.all-attributes value="true"/>
    </formats>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" lefthand="true" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-474341.61,-6203639.12" convBoundary="0.00,-0.00,729.45,5641.80" origBoundary="-3.411242,55.977424,-3.400000,56.028115" projParameter="+proj=utm +zone=30 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.bridleway" priority="1" numLanes="1" speed="2.78" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.bus_guideway" priority="1" numLanes="1" speed="27.78" allow="bus" oneway="1"/>
    <type id="highway.cycleway" priority="1" numLanes="1" speed="5.56" allow="bicycle" oneway="0" width="1.00"/>
    <type id="highway.footway" priority="1" numLanes="1" speed="2.78" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.ford" priority="1" numLanes="1" speed="2.78" allow="army" oneway="0"/>
    <type id="highway.living_street" priority="2" numLanes="1" speed="2.78" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.motorway" priority="14" numLanes="2" speed="39.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="9" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.path" priority="1" numLanes="1" speed="5.56" allow="pedestrian bicycle" oneway="0" width="2.00"/>
    <type id="highway.pedestrian" priority="1" numLanes="1" speed="2.78" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.primary" priority="12" numLanes="2" speed="27.78" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.primary_link" priority="7" numLanes="1" speed="22.22" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.raceway" priority="15" numLanes="2" speed="83.33" allow="vip" oneway="0"/>
    <type id="highway.residential" priority="3" numLanes="1" speed="13.89" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.secondary" priority="11" numLanes="1" speed="27.78" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.secondary_link" priority="6" numLanes="1" speed="22.22" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.service" priority="1" numLanes="1" speed="5.56" allow="pedestrian delivery bicycle" oneway="0"/>
    <type id="highway.stairs" priority="1" numLanes="1" speed="1.39" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.step" priority="1" numLanes="1" speed="1.39" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.steps" priority="1" numLanes="1" speed="1.39" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.tertiary" priority="10" numLanes="1" speed="22.22" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.tertiary_link" priority="5" numLanes="1" speed="22.22" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.track" priority="1" numLanes="1" speed="5.56" allow="pedestrian motorcycle moped bicycle" oneway="0"/>
    <type id="highway.trunk" priority="13" numLanes="2" speed="27.78" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.trunk_link" priority="8" numLanes="1" speed="22.22" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.unclassified" priority="4" numLanes="1" speed="13.89" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="highway.unsurfaced" priority="1" numLanes="1" speed="8.33" disallow="tram rail_urban rail rail_electric rail_fast ship" oneway="0"/>
    <type id="railway.highspeed" priority="21" numLanes="1" speed="69.44" allow="rail_fast" oneway="1"/>
    <type id="railway.light_rail" priority="19" numLanes="1" speed="27.78" allow="rail_urban" oneway="1"/>
    <type id="railway.preserved" priority="16" numLanes="1" speed="27.78" allow="rail" oneway="1"/>
    <type id="railway.rail" priority="20" numLanes="1" speed="44.44" allow="rail" oneway="1"/>
    <type id="railway.subway" priority="18" numLanes="1" speed="27.78" allow="rail_urban" oneway="1"/>
    <type id="railway.tram" priority="17" numLanes="1" speed="13.89" allow="tram" oneway="1"/>

    <edge id=":1_0" function="internal">
        <lane id=":1_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="5.33" width="3.65" shape="698.62,-0.01 697.70,-1.37 696.78,-1.82 695.87,-1.36 694.97,0.01"/>
    </edge>
    <edge id=":2_0" function="internal">
        <lane id=":2_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="15.30" width="3.65" shape="706.94,807.45 706.85,792.15"/>
        <lane id=":2_0_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="15.30" width="3.65" shape="703.29,807.47 703.20,792.17"/>
    </edge>
    <edge id=":2_2" function="internal">
        <lane id=":2_2_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="9.05" length="4.23" width="3.65" shape="703.29,807.47 702.45,803.33"/>
    </edge>
    <edge id=":2_3" function="internal">
        <lane id=":2_3_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="1.65" width="3.65" shape="703.29,807.47 702.37,806.10"/>
    </edge>
    <edge id=":2_11" function="internal">
        <lane id=":2_11_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="9.05" length="14.09" width="3.65" shape="702.45,803.33 699.97,800.38 695.86,798.63 690.11,798.07"/>
    </edge>
    <edge id=":2_12" function="internal">
        <lane id=":2_12_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="3.69" width="3.65" shape="702.37,806.10 701.46,805.65 700.55,806.11 699.64,807.49"/>
    </edge>
    <edge id=":2_4" function="internal">
        <lane id=":2_4_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="6.67" length="9.39" width="3.65" shape="690.13,801.72 692.68,802.07 694.51,803.15 695.61,804.96 695.99,807.51"/>
    </edge>
    <edge id=":2_5" function="internal">
        <lane id=":2_5_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="9.05" length="18.32" width="3.65" shape="690.13,801.72 695.87,801.09 699.96,799.29 702.41,796.32 703.20,792.17"/>
    </edge>
    <edge id=":2_6" function="internal">
        <lane id=":2_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="5.33" width="3.65" shape="690.13,801.72 691.50,800.80 691.95,799.88 691.49,798.97 690.11,798.07"/>
    </edge>
    <edge id=":2_7" function="internal">
        <lane id=":2_7_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="6.67" length="9.39" width="3.65" shape="695.90,792.21 695.55,794.76 694.47,796.59 692.66,797.69 690.11,798.07"/>
    </edge>
    <edge id=":2_8" function="internal">
        <lane id=":2_8_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="15.30" width="3.65" shape="695.90,792.21 695.99,807.51"/>
        <lane id=":2_8_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="15.30" width="3.65" shape="699.55,792.19 699.64,807.49"/>
    </edge>
    <edge id=":2_10" function="internal">
        <lane id=":2_10_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="1.65" width="3.65" shape="699.55,792.19 700.47,793.55"/>
    </edge>
    <edge id=":2_13" function="internal">
        <lane id=":2_13_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="3.69" width="3.65" shape="700.47,793.55 701.39,794.00 702.30,793.54 703.20,792.17"/>
    </edge>
    <edge id=":3_0" function="internal">
        <lane id=":3_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="710.37,1399.67 710.37,1399.67"/>
        <lane id=":3_0_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="706.72,1399.69 706.72,1399.69"/>
    </edge>
    <edge id=":3_2" function="internal">
        <lane id=":3_2_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="699.42,1399.73 699.42,1399.73"/>
        <lane id=":3_2_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="703.07,1399.71 703.07,1399.71"/>
    </edge>
    <edge id=":4_0" function="internal">
        <lane id=":4_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="715.58,2299.48 715.58,2299.48"/>
        <lane id=":4_0_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="711.93,2299.50 711.93,2299.50"/>
    </edge>
    <edge id=":4_2" function="internal">
        <lane id=":4_2_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="704.63,2299.54 704.63,2299.54"/>
        <lane id=":4_2_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="708.28,2299.52 708.28,2299.52"/>
    </edge>
    <edge id=":5_0" function="internal">
        <lane id=":5_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="720.79,3199.29 720.79,3199.29"/>
        <lane id=":5_0_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="717.14,3199.31 717.14,3199.31"/>
    </edge>
    <edge id=":5_2" function="internal">
        <lane id=":5_2_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="709.84,3199.35 709.84,3199.35"/>
        <lane id=":5_2_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="713.49,3199.33 713.49,3199.33"/>
    </edge>
    <edge id=":6_0" function="internal">
        <lane id=":6_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="725.66,4042.11 725.66,4042.11"/>
        <lane id=":6_0_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="722.01,4042.13 722.01,4042.13"/>
    </edge>
    <edge id=":6_2" function="internal">
        <lane id=":6_2_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="714.71,4042.18 714.71,4042.18"/>
        <lane id=":6_2_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="0.10" width="3.65" shape="718.36,4042.15 718.36,4042.15"/>
    </edge>
    <edge id=":8_0" function="internal">
        <lane id=":8_0_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="5.33" width="3.65" shape="727.63,5641.81 728.55,5643.17 729.46,5643.63 730.37,5643.16 731.28,5641.79"/>
    </edge>
    <edge id=":9_0" function="internal">
        <lane id=":9_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship" speed="3.90" length="5.33" width="3.65" shape="-0.01,802.12 -1.37,803.04 -1.82,803.96 -1.36,804.86 0.01,805.77"/>
    </edge>

    <edge id="-100" from="2" to="1" priority="13" type="highway.trunk">
        <lane id="-100_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="792.19" width="3.65" shape="706.85,792.15 702.27,-0.03"/>
        <lane id="-100_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="792.19" width="3.65" shape="703.20,792.17 698.62,-0.01"/>
    </edge>
    <edge id="-101" from="3" to="2" priority="13" type="highway.trunk">
        <lane id="-101_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="592.23" width="3.65" shape="710.37,1399.67 706.94,807.45"/>
        <lane id="-101_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="592.23" width="3.65" shape="706.72,1399.69 703.29,807.47"/>
    </edge>
    <edge id="-201" from="4" to="3" priority="13" type="highway.trunk">
        <lane id="-201_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="715.58,2299.48 710.37,1399.67"/>
        <lane id="-201_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="711.93,2299.50 706.72,1399.69"/>
        <param key="bridge" value="yes"/>
        <param key="layer" value="1"/>
    </edge>
    <edge id="-202" from="5" to="4" priority="13" type="highway.trunk">
        <lane id="-202_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="720.79,3199.29 715.58,2299.48"/>
        <lane id="-202_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="717.14,3199.31 711.93,2299.50"/>
        <param key="bridge" value="yes"/>
        <param key="layer" value="1"/>
    </edge>
    <edge id="-203" from="6" to="5" priority="13" type="highway.trunk">
        <lane id="-203_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="842.84" width="3.65" shape="725.66,4042.11 720.79,3199.29"/>
        <lane id="-203_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="842.84" width="3.65" shape="722.01,4042.13 717.14,3199.31"/>
        <param key="bridge" value="yes"/>
        <param key="layer" value="1"/>
    </edge>
    <edge id="-301" from="8" to="6" priority="13" type="highway.trunk" shape="729.45,5641.80 724.82,4841.98 720.19,4042.14">
        <lane id="-301_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="1599.68" width="3.65" shape="734.93,5641.77 730.29,4841.95 725.66,4042.11"/>
        <lane id="-301_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="1599.68" width="3.65" shape="731.28,5641.79 726.64,4841.97 722.01,4042.13"/>
    </edge>
    <edge id="-400" from="2" to="9" priority="3" type="highway.residential" shape="701.42,799.83 350.71,801.87 0.00,803.94">
        <lane id="-400_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship" speed="13.41" length="690.14" width="3.65" shape="690.11,798.07 350.70,800.05 -0.01,802.12"/>
    </edge>
    <edge id="100" from="1" to="2" priority="13" type="highway.trunk">
        <lane id="100_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="792.19" width="3.65" shape="691.32,0.03 695.90,792.21"/>
        <lane id="100_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="792.19" width="3.65" shape="694.97,0.01 699.55,792.19"/>
    </edge>
    <edge id="101" from="2" to="3" priority="13" type="highway.trunk">
        <lane id="101_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="592.23" width="3.65" shape="695.99,807.51 699.42,1399.73"/>
        <lane id="101_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="592.23" width="3.65" shape="699.64,807.49 703.07,1399.71"/>
    </edge>
    <edge id="201" from="3" to="4" priority="13" type="highway.trunk">
        <lane id="201_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="699.42,1399.73 704.63,2299.54"/>
        <lane id="201_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="703.07,1399.71 708.28,2299.52"/>
        <param key="bridge" value="yes"/>
        <param key="layer" value="1"/>
    </edge>
    <edge id="202" from="4" to="5" priority="13" type="highway.trunk">
        <lane id="202_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="704.63,2299.54 709.84,3199.35"/>
        <lane id="202_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="899.82" width="3.65" shape="708.28,2299.52 713.49,3199.33"/>
        <param key="bridge" value="yes"/>
        <param key="layer" value="1"/>
    </edge>
    <edge id="203" from="5" to="6" priority="13" type="highway.trunk">
        <lane id="203_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="842.84" width="3.65" shape="709.84,3199.35 714.71,4042.18"/>
        <lane id="203_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="842.84" width="3.65" shape="713.49,3199.33 718.36,4042.15"/>
        <param key="bridge" value="yes"/>
        <param key="layer" value="1"/>
    </edge>
    <edge id="301" from="6" to="8" priority="13" type="highway.trunk" shape="720.19,4042.14 724.82,4841.98 729.45,5641.80">
        <lane id="301_0" index="0" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="1599.68" width="3.65" shape="714.71,4042.18 719.34,4842.01 723.98,5641.83"/>
        <lane id="301_1" index="1" disallow="pedestrian bicycle tram rail_urban rail rail_electric rail_fast ship" speed="31.29" length="1599.68" width="3.65" shape="718.36,4042.15 722.99,4841.99 727.63,5641.81"/>
    </edge>
    <edge id="400" from="9" to="2" priority="3" type="highway.residential" shape="0.00,803.94 350.71,801.87 701.42,799.83">
        <lane id="400_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship" speed="13.41" length="690.14" width="3.65" shape="0.01,805.77 350.72,803.70 690.13,801.72"/>
    </edge>

    <junction id="1" type="priority" x="696.80" y="-0.00" incLanes="-100_0 -100_1" intLanes=":1_0_0" shape="696.80,-0.00 704.10,-0.04 696.80,-0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="2" type="priority" x="701.42" y="799.83" incLanes="-101_0 -101_1 400_0 100_0 100_1" intLanes=":2_0_0 :2_0_1 :2_11_0 :2_12_0 :2_4_0 :2_5_0 :2_6_0 :2_7_0 :2_8_0 :2_8_1 :2_13_0" shape="708.77,807.44 694.17,807.52 693.71,805.30 693.15,804.53 692.37,803.98 691.37,803.65 690.14,803.54 690.10,796.24 692.32,795.79 693.10,795.23 693.65,794.45 693.98,793.44 694.08,792.22 708.68,792.14">
        <request index="0"  response="00000000000" foes="10000100000" cont="0"/>
        <request index="1"  response="00000000000" foes="10000100000" cont="0"/>
        <request index="2"  response="01110000000" foes="01111100000" cont="1"/>
        <request index="3"  response="01100000000" foes="01100000000" cont="1"/>
        <request index="4"  response="01100000000" foes="01100000000" cont="0"/>
        <request index="5"  response="01100000111" foes="11100000111" cont="0"/>
        <request index="6"  response="00010000100" foes="00010000100" cont="0"/>
        <request index="7"  response="00000000000" foes="00001000100" cont="0"/>
        <request index="8"  response="00000000000" foes="00000111100" cont="0"/>
        <request index="9"  response="00000000000" foes="00000111100" cont="0"/>
        <request index="10" response="00000100011" foes="00000100011" cont="1"/>
    </junction>
    <junction id="3" type="priority" x="704.89" y="1399.70" incLanes="-201_0 -201_1 101_0 101_1" intLanes=":3_0_0 :3_0_1 :3_2_0 :3_2_1" shape="712.19,1399.66 697.60,1399.75 712.19,1399.66">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="4" type="priority" x="710.10" y="2299.51" incLanes="-202_0 -202_1 201_0 201_1" intLanes=":4_0_0 :4_0_1 :4_2_0 :4_2_1" shape="717.40,2299.47 702.80,2299.55 717.40,2299.47">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="5" type="priority" x="715.31" y="3199.32" incLanes="-203_0 -203_1 202_0 202_1" intLanes=":5_0_0 :5_0_1 :5_2_0 :5_2_1" shape="722.61,3199.28 708.01,3199.36 722.61,3199.28">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="6" type="priority" x="720.19" y="4042.14" incLanes="-301_0 -301_1 203_0 203_1" intLanes=":6_0_0 :6_0_1 :6_2_0 :6_2_1" shape="727.49,4042.10 712.89,4042.19 727.49,4042.10">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="8" type="priority" x="729.45" y="5641.80" incLanes="301_0 301_1" intLanes=":8_0_0" shape="729.45,5641.80 722.15,5641.84 729.45,5641.80">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="9" type="priority" x="0.00" y="803.94" incLanes="-400_0" intLanes=":9_0_0" shape="0.00,803.94 -0.02,800.29 0.00,803.94">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <junction id=":2_11_0" type="internal" x="702.45" y="803.33" incLanes=":2_2_0 100_0 100_1" intLanes=":2_5_0 :2_6_0 :2_7_0 :2_8_0 :2_8_1"/>
    <junction id=":2_12_0" type="internal" x="702.37" y="806.10" incLanes=":2_3_0 100_0 100_1 400_0" intLanes=":2_4_0 :2_8_0 :2_8_1"/>
    <junction id=":2_13_0" type="internal" x="700.47" y="793.55" incLanes=":2_10_0 -101_0 -101_1 400_0" intLanes=":2_0_0 :2_0_1 :2_5_0"/>

    <connection from="-100" to="100" fromLane="1" toLane="1" via=":1_0_0" dir="T" state="M"/>
    <connection from="-101" to="-100" fromLane="0" toLane="0" via=":2_0_0" dir="s" state="M"/>
    <connection from="-101" to="-100" fromLane="1" toLane="1" via=":2_0_1" dir="s" state="M"/>
    <connection from="-101" to="-400" fromLane="1" toLane="0" via=":2_2_0" dir="r" state="m"/>
    <connection from="-101" to="101" fromLane="1" toLane="1" via=":2_3_0" dir="T" state="m"/>
    <connection from="-201" to="-101" fromLane="0" toLane="0" via=":3_0_0" dir="s" state="M"/>
    <connection from="-201" to="-101" fromLane="1" toLane="1" via=":3_0_1" dir="s" state="M"/>
    <connection from="-202" to="-201" fromLane="0" toLane="0" via=":4_0_0" dir="s" state="M"/>
    <connection from="-202" to="-201" fromLane="1" toLane="1" via=":4_0_1" dir="s" state="M"/>
    <connection from="-203" to="-202" fromLane="0" toLane="0" via=":5_0_0" dir="s" state="M"/>
    <connection from="-203" to="-202" fromLane="1" toLane="1" via=":5_0_1" dir="s" state="M"/>
    <connection from="-301" to="-203" fromLane="0" toLane="0" via=":6_0_0" dir="s" state="M"/>
    <connection from="-301" to="-203" fromLane="1" toLane="1" via=":6_0_1" dir="s" state="M"/>
    <connection from="-400" to="400" fromLane="0" toLane="0" via=":9_0_0" dir="T" state="M"/>
    <connection from="100" to="-400" fromLane="0" toLane="0" via=":2_7_0" dir="l" state="M"/>
    <connection from="100" to="101" fromLane="0" toLane="0" via=":2_8_0" dir="s" state="M"/>
    <connection from="100" to="101" fromLane="1" toLane="1" via=":2_8_1" dir="s" state="M"/>
    <connection from="100" to="-100" fromLane="1" toLane="1" via=":2_10_0" dir="T" state="m"/>
    <connection from="101" to="201" fromLane="0" toLane="0" via=":3_2_0" dir="s" state="M"/>
    <connection from="101" to="201" fromLane="1" toLane="1" via=":3_2_1" dir="s" state="M"/>
    <connection from="201" to="202" fromLane="0" toLane="0" via=":4_2_0" dir="s" state="M"/>
    <connection from="201" to="202" fromLane="1" toLane="1" via=":4_2_1" dir="s" state="M"/>
    <connection from="202" to="203" fromLane="0" toLane="0" via=":5_2_0" dir="s" state="M"/>
    <connection from="202" to="203" fromLane="1" toLane="1" via=":5_2_1" dir="s" state="M"/>
    <connection from="203" to="301" fromLane="0" toLane="0" via=":6_2_0" dir="s" state="M"/>
    <connection from="203" to="301" fromLane="1" toLane="1" via=":6_2_1" dir="s" state="M"/>
    <connection from="301" to="-301" fromLane="1" toLane="1" via=":8_0_0" dir="T" state="M"/>
    <connection from="400" to="101" fromLane="0" toLane="0" via=":2_4_0" dir="l" state="m"/>
    <connection from="400" to="-100" fromLane="0" toLane="1" via=":2_5_0" dir="r" state="m"/>
    <connection from="400" to="-400" fromLane="0" toLane="0" via=":2_6_0" dir="T" state="m"/>

    <connection from=":1_0" to="100" fromLane="0" toLane="1" dir="T" state="M"/>
    <connection from=":2_0" to="-100" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2_0" to="-100" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2_2" to="-400" fromLane="0" toLane="0" via=":2_11_0" dir="r" state="m"/>
    <connection from=":2_11" to="-400" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":2_3" to="101" fromLane="0" toLane="1" via=":2_12_0" dir="T" state="m"/>
    <connection from=":2_12" to="101" fromLane="0" toLane="1" dir="T" state="M"/>
    <connection from=":2_4" to="101" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":2_5" to="-100" fromLane="0" toLane="1" dir="r" state="M"/>
    <connection from=":2_6" to="-400" fromLane="0" toLane="0" dir="T" state="M"/>
    <connection from=":2_7" to="-400" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":2_8" to="101" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2_8" to="101" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2_10" to="-100" fromLane="0" toLane="1" via=":2_13_0" dir="T" state="m"/>
    <connection from=":2_13" to="-100" fromLane="0" toLane="1" dir="T" state="M"/>
    <connection from=":3_0" to="-101" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3_0" to="-101" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":3_2" to="201" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3_2" to="201" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4_0" to="-201" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4_0" to="-201" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4_2" to="202" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4_2" to="202" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":5_0" to="-202" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":5_0" to="-202" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":5_2" to="203" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":5_2" to="203" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":6_0" to="-203" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":6_0" to="-203" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":6_2" to="301" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":6_2" to="301" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":8_0" to="-301" fromLane="0" toLane="1" dir="T" state="M"/>
    <connection from=":9_0" to="400" fromLane="0" toLane="0" dir="T" state="M"/>

</net>
