# The SUMO network with the bridge found by `wvbi traffic inspect`: every
# lane (grey), the lanes on the approach platforms (blue) and on the deck
# (red), the road's axis (black, A1 and A2 marked). network.dat holds the
# lane shapes, one block per group. Edit and rerun `gnuplot network.gp` here.
set terminal pngcairo size 1400,1000 font ',10'
set output 'network.png'
set title '@TITLE@' noenhanced
set size ratio -1
set grid
set xlabel 'network x [m]'
set ylabel 'network y [m]'
set key outside right top
plot 'network.dat' index 0 using 1:2 with lines lc rgb '#b0b0b0' lw 1 title 'other lanes', \
     '' index 1 using 1:2 with lines lc rgb '#1f5fbf' lw 2 title 'on the platforms', \
     '' index 2 using 1:2 with lines lc rgb '#d62728' lw 2 title 'on the deck', \
     '' index 3 using 1:2 with lines lc rgb 'black' lw 1 dt 2 title 'axis (platforms, deck)', \
     '' index 4 using 1:2:3 with labels point pt 7 ps 1 offset 1,1 notitle
