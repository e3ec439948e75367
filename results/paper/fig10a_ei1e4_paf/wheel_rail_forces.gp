# Written by eeh 0.1.0. Redraw with `gnuplot wheel_rail_forces.gp` in this directory.
if (!exists("outfile")) outfile = 'wheel_rail_forces.png'
if (!exists("datafile")) datafile = 'wheel_rail_forces.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "wheel-rail contact forces"
set xlabel "time [s]"
set ylabel "wheel-rail force [N]"
plot datafile index 0 using 1:2 with lines lw 1.5 title "F_w1", \
     datafile index 1 using 1:2 with lines lw 1.5 title "F_w2", \
     datafile index 2 using 1:2 with lines lw 1.5 title "F_w3", \
     datafile index 3 using 1:2 with lines lw 1.5 title "F_w4"
