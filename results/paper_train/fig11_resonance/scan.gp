# Written by eeh 0.1.0. Redraw with `gnuplot scan.gp` in this directory.
# title: scan: paf along lever.EI
if (!exists("outfile")) outfile = 'scan.png'
if (!exists("datafile")) datafile = 'scan.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "lever bending stiffness E_{l} I_{l} [N·m²]"
set ylabel "power amplification factor [–]"
set logscale x
set xrange [75.8577575:1318256.74]
set format x '10^{%L}'
set key on
plot datafile index 0 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "", \
     100 with lines dt 2 lw 1.5 lc rgb 'black' title "rigid lever r_{l}\\^2 = 100"
