# Draws scatter_single_35kN.png from scatter_single_35kN.csv; edit and run `gnuplot scatter_single_35kN.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'scatter_single_35kN.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'Seed scatter of Bg against the Weibull modulus m: single_35kN, 8 seeds (strength)' noenhanced
set xlabel 'Weibull modulus m'
set ylabel 'Bg (%)'
set key left top
set offsets 0.3, 0.3, 0, 0
set arrow from graph 0, first 0.8149 to graph 1, first 0.8149 nohead dt 2 lc rgb 'black'
set arrow from graph 0, first 1.2227 to graph 1, first 1.2227 nohead dt 2 lc rgb 'black'
set label 'measured min / max (3 repetitions)' at graph 0.02, first 1.2227 offset 0,0.6 font 'Sans,9'
plot 'scatter_single_35kN.csv' using 2:(strcol(1) eq 'seed' ? $3 : NaN) with points pt 7 ps 0.7 lc rgb '#a0a0c0' title 'one seed', \
  '' using 2:(strcol(1) eq 'summary' ? $3 : NaN):4:5 with yerrorbars pt 5 ps 1.2 lw 2 lc rgb '#2040a0' title 'mean, min-max'
