# Mean ratios against the driving speed with +-sigma bands (paper Figs. 14-15), at the highest wind speed.
# Edit and rerun with `gnuplot ratios_options.gp` in this folder.
set terminal pngcairo size 1500,500 font ',10'
set output 'ratios_options.png'
set termoption noenhanced
set grid
set xlabel 'V [km/h]'
set style fill transparent solid 0.2 noborder
set key top left
@XRANGE@
set datafile missing '?'
N = @N@
TITLES = '@TITLES@'
set multiplot layout 1,3
do for [q = 0:2] {
  set title word('accident comfort_driver ped_vertical', q + 1)
  plot for [i = 0:N-1] 'plot_options.dat' index (q * N + i) using 1:($2 - $3):($2 + $3) with filledcurves notitle, \
       for [i = 0:N-1] 'plot_options.dat' index (q * N + i) using 1:2 with linespoints lw 2 title word(TITLES, i + 1)
}
unset multiplot
