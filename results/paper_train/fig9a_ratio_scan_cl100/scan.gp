# Written by eeh 0.1.0. Redraw with `gnuplot scan.gp` in this directory.
# title: scan: paf along lever.ratio
if (!exists("outfile")) outfile = 'scan.png'
if (!exists("datafile")) datafile = 'scan.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "leverage ratio r_{l} = l_{a} / l_{b} [–]"
set ylabel "power amplification factor [–]"
set key off
plot datafile index 0 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title ""
