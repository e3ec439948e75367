# Written by eeh 0.1.0. Redraw with `gnuplot scenarios.gp` in this directory.
if (!exists("outfile")) outfile = 'scenarios.png'
if (!exists("datafile")) datafile = 'scenarios.dat'
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output outfile
set grid
set key outside right top
set title "energy_per_day per scenario: robust and nominal designs"
set xlabel "vehicle.speed [m/s]"
set ylabel "energy_per_day [J/day]"
plot datafile index 0 using 1:2 with points pt 7 ps 0.5 title "robust optimum", \
     datafile index 1 using 1:2 with points pt 7 ps 0.5 title "nominal optimum", \
     datafile index 2 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "robust, weighted mean", \
     datafile index 3 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "nominal, weighted mean"
