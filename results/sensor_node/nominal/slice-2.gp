# Written by eeh 0.1.0. Redraw with `gnuplot slice-2.gp` in this directory.
# title: measurements a day the sensor node can afford along lever.ratio (leverage ratio r_l = l_a / l_b) over its search range, through the optimum
if (!exists("outfile")) outfile = 'slice-2.png'
if (!exists("datafile")) datafile = 'slice-2.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "leverage ratio r_{l} = l_{a} / l_{b} [–]"
set ylabel "measurements a day the sensor node can afford [1/day]"
set key on
plot datafile index 0 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "", \
     datafile index 1 using 1:2 with points pt 7 ps 2 title "optimum"
