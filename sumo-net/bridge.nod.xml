<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes of the Queensferry-like bridge network: x along the deck from
     abutment A1 (m), the approach platforms 340 m long on both sides. -->
<nodes>
    <node id="W"  x="-340.0" y="0.0"/>  <!-- start of the west (upstream for forward traffic) platform -->
    <node id="A1" x="0.0"    y="0.0"/>  <!-- abutment A1 -->
    <node id="A2" x="2643.0" y="0.0"/>  <!-- abutment A2 -->
    <node id="E"  x="2983.0" y="0.0"/>  <!-- end of the east platform -->
</nodes>
