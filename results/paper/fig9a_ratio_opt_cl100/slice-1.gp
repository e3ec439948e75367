# Written by eeh 0.1.0. Redraw with `gnuplot slice-1.gp` in this directory.
if (!exists("outfile")) outfile = 'slice-1.png'
if (!exists("datafile")) datafile = 'slice-1.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "paf along lever.ratio through the search (one-way) optimum"
set xlabel "lever.ratio [1]"
set ylabel "paf [1]"
plot datafile index 0 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "paf", \
     datafile index 1 using 1:2 with points pt 7 ps 2 title "optimum"
