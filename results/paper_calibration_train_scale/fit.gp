# Written by eeh 0.1.0. Redraw with `gnuplot fit.gp` in this directory.
# title: fitted / target value (targets 1..3 as in the table)
if (!exists("outfile")) outfile = 'fit.png'
if (!exists("datafile")) datafile = 'fit.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "target number"
set ylabel "fitted / target"
set key on
plot datafile index 0 using 1:2 with lines lw 1.5 title "target", \
     datafile index 1 using 1:2 with points pt 7 ps 2 title "fitted"
