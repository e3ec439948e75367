# Written by eeh 0.1.0. Redraw with `gnuplot pareto.gp` in this directory.
# title: Pareto front
if (!exists("outfile")) outfile = 'pareto.png'
if (!exists("datafile")) datafile = 'pareto.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "mean electrical power over the window [W]"
set ylabel "max |far-end displacement relative to the coil| [mm]"
set key on
plot datafile index 0 using 1:($2/0.001) with points pt 7 ps 0.5 title "evaluated", \
     datafile index 1 using 1:($2/0.001) with linespoints pt 7 ps 0.6 lw 1.5 title "front"
