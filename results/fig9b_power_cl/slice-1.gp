# Written by eeh 0.1.0. Redraw with `gnuplot slice-1.gp` in this directory.
# title: mean electrical power over the window along harvester.Cl (equivalent electromagnetic damping C_l) over its search range, through the one-way optimum
if (!exists("outfile")) outfile = 'slice-1.png'
if (!exists("datafile")) datafile = 'slice-1.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "equivalent electromagnetic damping C_{l} [N·s/m]"
set ylabel "mean electrical power over the window [mW]"
set logscale x
set xrange [0.758577575:13182.5674]
set format x '10^{%L}'
set key on
plot datafile index 0 using 1:($2/0.001) with linespoints pt 7 ps 0.6 lw 1.5 title "one-way slice (the search's model)", \
     datafile index 1 using 1:($2/0.001) with points pt 7 ps 2 title "one-way optimum", \
     datafile index 2 using 1:($2/0.001) with points pt 7 ps 2 title "two-way optimum (the answer)"
