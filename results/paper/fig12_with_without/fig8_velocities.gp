# Written by eeh 0.1.0. Redraw with `gnuplot fig8_velocities.gp` in this directory.
if (!exists("outfile")) outfile = 'fig8_velocities.png'
if (!exists("datafile")) datafile = 'fig8_velocities.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "rail velocity at the harvester vs lever far-end velocity (paper Fig. 8)"
set xlabel "time [s]"
set ylabel "velocity [m/s]"
plot datafile index 0 using 1:2 with lines lw 1.5 title "rail v_rail", \
     datafile index 1 using 1:2 with lines lw 1.5 title "far end v_tip (rel. to coil)"
