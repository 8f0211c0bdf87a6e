# Convoy against stochastic traffic: per-vehicle accident ratio by scenario and class (mean and 95th percentile).
# Edit and rerun with `gnuplot comparison.gp` in this folder.
set terminal pngcairo size 1100,600 font ',10'
set output 'comparison.png'
set termoption noenhanced
set datafile separator ','
set grid
set xlabel 'U [m/s]'
set ylabel 'per-vehicle accident ratio'
set key outside right
set offsets 1, 1, 0, 0
@XRANGE@
plot 'comparison.csv' every ::1 using ((strcol(4) eq 'accident') ? $2 : 1/0):6 with points pt 7 ps 1.5 title 'mean', \
     '' every ::1 using ((strcol(4) eq 'accident') ? $2 : 1/0):8 with points pt 6 ps 1.5 title 'p95', \
     '' every ::1 using ((strcol(4) eq 'accident') ? $2 : 1/0):6:(strcol(1).' '.strcol(3)) with labels font ',8' offset 0,1 notitle, \
     1 lc rgb 'black' dt 2 notitle
