<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes of the Queensferry-like bridge network: x along the deck from
     abutment A1 (m), the approach platforms 340 m long on both sides. Each
     carriageway has its own nodes, 3 m either side of the deck axis (y = 0),
     so that the 6 m median of the deck cross-section (bridge.deck) is in the
     network too and every lane centre sits at its deck eccentricity
     (+-4.825, +-8.475, +-12.125 m). -->
<nodes>
    <node id="W_f"  x="-340.0" y="3.0"/>   <!-- start of the west platform, forward carriageway -->
    <node id="A1_f" x="0.0"    y="3.0"/>   <!-- abutment A1 -->
    <node id="A2_f" x="2643.0" y="3.0"/>   <!-- abutment A2 -->
    <node id="E_f"  x="2983.0" y="3.0"/>   <!-- end of the east platform -->
    <node id="E_b"  x="2983.0" y="-3.0"/>  <!-- start of the east platform, backward carriageway -->
    <node id="A2_b" x="2643.0" y="-3.0"/>
    <node id="A1_b" x="0.0"    y="-3.0"/>
    <node id="W_b"  x="-340.0" y="-3.0"/>
</nodes>
