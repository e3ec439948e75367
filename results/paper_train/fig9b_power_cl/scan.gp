# Written by eeh 0.1.0. Redraw with `gnuplot scan.gp` in this directory.
# title: scan: power_mean along harvester.Cl
if (!exists("outfile")) outfile = 'scan.png'
if (!exists("datafile")) datafile = 'scan.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "equivalent electromagnetic damping C_{l} [N·s/m]"
set ylabel "mean electrical power over the window [mW]"
set logscale x
set xrange [0.758577575:13182.5674]
set format x '10^{%L}'
set key off
plot datafile index 0 using 1:($2/0.001) with linespoints pt 7 ps 0.6 lw 1.5 title ""
