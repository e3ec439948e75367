# docs/service_speed_paf.gp: docs/service_speed_paf.png (docs/designing-for-service.md, "Sharp
# resonance, fragile to speed"): PAF against train speed for the paper_train lever (8 cars) and
# the robust lever (one car), from the committed scans results/service_speed_train/scan.csv and
# results/service_speed_robust/scan.csv (.ci/regenerate-results writes them).
# Redraw from the repository root: gnuplot docs/service_speed_paf.gp
set terminal pngcairo size 1000,600 noenhanced font 'sans,10'
set output 'docs/service_speed_paf.png'
set datafile separator ','
set grid
set key top right
set title "PAF against train speed (two-way, C_l = 100 N s/m)"
set xlabel "train speed [km/h]"
set ylabel "power amplification factor"
plot 'results/service_speed_train/scan.csv' every ::1 using ($2*3.6):3 with linespoints pt 7 ps 0.7 lw 1.5 \
       title "paper_train lever: 8 cars, tip 10 kg, r_l 10, EI 1.29e4 (zeta 0.053, f_n 13.9 Hz)", \
     'results/service_speed_robust/scan.csv' every ::1 using ($2*3.6):3 with linespoints pt 5 ps 0.7 lw 1.5 \
       title "robust lever: 1 car, r_l 7.33, EI 13 892 (zeta 0.146, f_n 69.9 Hz)", \
     100 with lines dt 2 lc rgb 'black' title "r_l^2 = 100 (rigid lever, r_l 10)"
