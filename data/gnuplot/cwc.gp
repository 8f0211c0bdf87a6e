# Critical wind curves (paper Fig. 13): the critical driving speed against the mean wind speed.
# Edit and rerun with `gnuplot cwc.gp` in this folder.
set terminal pngcairo size 1500,500 font ',10'
set output 'cwc.png'
set termoption noenhanced
set grid
set xlabel 'U [m/s]'
set ylabel 'V_C [km/h]'
@XRANGE@
set yrange [0:150]
set key bottom left
set datafile missing '?'
N = @N@
TITLES = '@TITLES@'
# the curves of each panel that have a critical speed (the others are left out)
array C[3] = ['@C0@', '@C1@', '@C2@']
set multiplot layout 1,3
do for [q = 0:2] {
  set title word('accident comfort_centroid comfort_driver', q + 1)
  if (strlen(C[q + 1]) == 0) {
    set label 1 'no critical speed at these wind speeds' at graph 0.5, 0.5 center
    plot NaN notitle
    unset label 1
  } else {
    plot for [i in C[q + 1]] 'plot_cwc.dat' index (q * N + i) using 1:2 with linespoints lw 2 title word(TITLES, i + 1)
  }
}
unset multiplot
