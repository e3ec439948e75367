# Written by eeh 0.1.0. Redraw with `gnuplot rail_velocity.gp` in this directory.
# title: rail velocity at the observation point
if (!exists("outfile")) outfile = 'rail_velocity.png'
if (!exists("datafile")) datafile = 'rail_velocity.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "time [ms]"
set ylabel "rail velocity [mm/s]"
set object 1 rect from 72, graph 0 to 388.79999999999995, graph 1 behind fc rgb '#e6e6e6' fs solid 1.0 noborder
set key on
plot datafile index 0 using ($1/0.001):($2/0.001) with lines lw 1.5 title "", \
     NaN with boxes fs solid 1.0 noborder lc rgb '#e6e6e6' title "evaluation window"
