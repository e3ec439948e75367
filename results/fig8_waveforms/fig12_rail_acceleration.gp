# Written by eeh 0.1.0. Redraw with `gnuplot fig12_rail_acceleration.gp` in this directory.
# title: rail acceleration at the harvester, with and without the EEH (paper Fig. 12)
if (!exists("outfile")) outfile = 'fig12_rail_acceleration.png'
if (!exists("datafile")) datafile = 'fig12_rail_acceleration.dat'
set terminal pngcairo size 1000,800 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "time [ms]"
set ylabel "rail acceleration [m/s²]"
set object 1 rect from 72, graph 0 to 388.79999999999995, graph 1 behind fc rgb '#e6e6e6' fs solid 1.0 noborder
set multiplot
set lmargin 12
set rmargin 4
set size 1,0.64
set origin 0,0.36
set bmargin 1
set format x ''
set xlabel ''
set key above horizontal
set key on
plot datafile index 0 using ($1/0.001):2 with lines lw 1.5 title "with EEH", \
     datafile index 1 using ($1/0.001):2 with lines lw 1.5 title "without EEH", \
     NaN with boxes fs solid 1.0 noborder lc rgb '#e6e6e6' title "evaluation window"
set size 1,0.36
set origin 0,0
set tmargin 0.5
set bmargin
set format x '% h'
unset title
unset logscale y
set format y '% h'
set autoscale y
set xlabel "time [ms]"
set ylabel "with - without [mm/s²]"
set key off
plot datafile index 2 using ($1/0.001):($2/0.001) with lines lw 1.5 title ""
unset multiplot
