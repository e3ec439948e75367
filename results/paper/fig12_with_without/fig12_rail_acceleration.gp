# Written by eeh 0.1.0. Redraw with `gnuplot fig12_rail_acceleration.gp` in this directory.
if (!exists("outfile")) outfile = 'fig12_rail_acceleration.png'
if (!exists("datafile")) datafile = 'fig12_rail_acceleration.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "rail acceleration at the harvester, with and without the EEH (paper Fig. 12)"
set xlabel "time [s]"
set ylabel "rail acceleration a_rail [m/s^2]"
plot datafile index 0 using 1:2 with lines lw 1.5 title "with EEH", \
     datafile index 1 using 1:2 with lines lw 1.5 title "without EEH"
