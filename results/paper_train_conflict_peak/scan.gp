# Written by eeh 0.1.0. Redraw with `gnuplot scan.gp` in this directory.
# title: scan of paf over the grid of lever.tip_mass and lever.EI
if (!exists("outfile")) outfile = 'scan.png'
if (!exists("datafile")) datafile = 'scan.dat'
set terminal pngcairo size 1000,600 enhanced font 'sans,10'
set output outfile
set grid
set key above horizontal samplen 2 spacing 1 font ',9'
set xlabel "harvester moving part carried at the far end [kg]"
set ylabel "lever bending stiffness E_{l} I_{l} [N·m²]"
set logscale y
set cblabel "power amplification factor [–]"
set view map
set pm3d map corners2color c1
set key off
set grid front
set autoscale xfix
set autoscale yfix
set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')
splot datafile using ($1/1):($2/1):($3/1) with pm3d notitle
