# The modelled road of `wvbi traffic inspect` in the SUMO network, zoomed to
# it with a margin: the lanes around it (grey), on the approach platforms
# (blue), on the deck (red), and beside or below it (orange: near the road
# but not on it, another level, a road or a footway the mapping left out);
# the road's axis (dashed, A1 and A2 marked) and the deck's supports.
# network.dat holds the lane shapes, one block per group. Edit and rerun
# `gnuplot network.gp` here.
set terminal pngcairo size 1400,1000 font ',10'
set output 'network.png'
set title '@TITLE@' noenhanced
set size ratio -1
set grid
set xlabel 'network x [m]'
set ylabel 'network y [m]'
set key outside right top
@RANGE@
@PLOT@
