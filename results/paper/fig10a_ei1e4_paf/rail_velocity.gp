# Written by eeh 0.1.0. Redraw with `gnuplot rail_velocity.gp` in this directory.
if (!exists("outfile")) outfile = 'rail_velocity.png'
if (!exists("datafile")) datafile = 'rail_velocity.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "rail velocity at the observation point"
set xlabel "time [s]"
set ylabel "rail velocity [m/s]"
plot datafile index 0 using 1:2 with lines lw 1.5 title "v_rail"
