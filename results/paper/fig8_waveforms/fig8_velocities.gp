# Written by eeh 0.1.0. Redraw with `gnuplot fig8_velocities.gp` in this directory.
# title: rail velocity at the harvester vs lever far-end velocity (paper Fig. 8)
if (!exists("outfile")) outfile = 'fig8_velocities.png'
if (!exists("datafile")) datafile = 'fig8_velocities.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "time [ms]"
set ylabel "velocity [mm/s]"
set object 1 rect from 78.722176178204492, graph 0 to 425.09975136230423, graph 1 behind fc rgb '#e6e6e6' fs solid 1.0 noborder
set key on
plot datafile index 0 using ($1/0.001):($2/0.001) with lines lw 1.5 title "rail", \
     datafile index 1 using ($1/0.001):($2/0.001) with lines lw 1.5 title "lever far end, relative to the coil", \
     NaN with boxes fs solid 1.0 noborder lc rgb '#e6e6e6' title "evaluation window"
