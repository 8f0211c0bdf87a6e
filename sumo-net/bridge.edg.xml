<?xml version="1.0" encoding="UTF-8"?>
<!-- Edges: both directions, 3 lanes of 3.65 m each, 120 km/h; "f" is forward
     (towards +x, A1 -> A2), "b" backward. Lane 0 is the kerb-side lane
     (left-hand traffic, netconvert \-\-lefthand). wvbi finds the deck from the
     scenario's bridge.axis (docs/traffic.md); the edge names are not special. -->
<edges>
    <edge id="west_f" from="W_f"  to="A1_f" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="deck_f" from="A1_f" to="A2_f" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="east_f" from="A2_f" to="E_f"  numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="east_b" from="E_b"  to="A2_b" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="deck_b" from="A2_b" to="A1_b" numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
    <edge id="west_b" from="A1_b" to="W_b"  numLanes="3" speed="33.33" width="3.65" spreadType="right"/>
</edges>
