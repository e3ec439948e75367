# Written by eeh 0.1.0. Redraw with `gnuplot fig12_wheel_rail_force.gp` in this directory.
if (!exists("outfile")) outfile = 'fig12_wheel_rail_force.png'
if (!exists("datafile")) datafile = 'fig12_wheel_rail_force.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "wheel-rail force of the leading wheel, with and without the EEH (paper Fig. 12)"
set xlabel "time [s]"
set ylabel "wheel-rail force F_w1 [N]"
plot datafile index 0 using 1:2 with lines lw 1.5 title "with EEH", \
     datafile index 1 using 1:2 with lines lw 1.5 title "without EEH"
