# Written by eeh 0.1.0. Redraw with `gnuplot wheel_rail_forces.gp` in this directory.
# title: wheel-rail contact forces
if (!exists("outfile")) outfile = 'wheel_rail_forces.png'
if (!exists("datafile")) datafile = 'wheel_rail_forces.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "time [ms]"
set ylabel "wheel-rail force [kN]"
set object 1 rect from 72, graph 0 to 388.79999999999995, graph 1 behind fc rgb '#e6e6e6' fs solid 1.0 noborder
set key on
plot datafile index 0 using ($1/0.001):($2/1000) with lines lw 1.5 title "F\\_harvester", \
     datafile index 1 using ($1/0.001):($2/1000) with lines lw 1.5 title "F\\_lever\\_rail", \
     NaN with boxes fs solid 1.0 noborder lc rgb '#e6e6e6' title "evaluation window"
