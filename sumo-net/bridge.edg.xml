<?xml version="1.0" encoding="UTF-8"?>
<!-- Edges: both directions, 3 lanes of 3.65 m each, 120 km/h; "f" is forward
     (towards +x, A1 -> A2), "b" backward. Lane 0 is the kerb-side lane
     (left-hand traffic, netconvert \-\-lefthand). wvbi maps edge and lane to
     the deck x and lane eccentricity (docs/traffic.md). -->
<edges>
    <edge id="west_f" from="W"  to="A1" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="deck_f" from="A1" to="A2" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="east_f" from="A2" to="E"  numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="east_b" from="E"  to="A2" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="deck_b" from="A2" to="A1" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="west_b" from="A1" to="W"  numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
</edges>
