# Written by eeh 0.1.0. Redraw with `gnuplot scenarios.gp` in this directory.
# title: measurements_per_day per scenario: robust and nominal designs
if (!exists("outfile")) outfile = 'scenarios.png'
if (!exists("datafile")) datafile = 'scenarios.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "train speed [m/s]"
set ylabel "measurements a day the sensor node can afford [1/day]"
set key on
plot datafile index 0 using 1:2 with points pt 7 ps 0.5 title "robust optimum", \
     datafile index 1 using 1:2 with points pt 7 ps 0.5 title "nominal optimum", \
     datafile index 2 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "robust, weighted mean", \
     datafile index 3 using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 title "nominal, weighted mean"
