# Written by eeh 0.1.0. Redraw with `gnuplot scan.gp` in this directory.
# title: scan: force_increase along eeh.count
if (!exists("outfile")) outfile = 'scan.png'
if (!exists("datafile")) datafile = 'scan.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "harvesters [–]"
set ylabel "relative increase of the max wheel-rail force caused by the EEH [–]"
set key off
plot datafile index 0 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title ""
