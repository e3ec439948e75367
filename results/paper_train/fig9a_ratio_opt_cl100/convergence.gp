# Written by eeh 0.1.0. Redraw with `gnuplot convergence.gp` in this directory.
# title: convergence of the search: fig9a_ratio_opt_cl100
if (!exists("outfile")) outfile = 'convergence.png'
if (!exists("datafile")) datafile = 'convergence.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "evaluation"
set ylabel "power amplification factor [–]"
set key on
plot datafile index 0 using 1:2 with points pt 7 ps 0.5 title "evaluated", \
     datafile index 1 using 1:2 with steps lw 2 title "best so far", \
     datafile index 2 using 1:2 with points pt 7 ps 2 title "optimum"
