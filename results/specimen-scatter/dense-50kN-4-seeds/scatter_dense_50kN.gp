# Draws scatter_dense_50kN.png from scatter_dense_50kN.csv; edit and run `gnuplot scatter_dense_50kN.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'scatter_dense_50kN.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'Seed scatter of Bg against the Weibull modulus m: dense_50kN, 4 seeds (both)' noenhanced
set xlabel 'Weibull modulus m'
set ylabel 'Bg (%)'
set key left top
set offsets 0.3, 0.3, 0, 0
set arrow from graph 0, first 2.5358 to graph 1, first 2.5358 nohead dt 2 lc rgb 'black'
set arrow from graph 0, first 3.2039 to graph 1, first 3.2039 nohead dt 2 lc rgb 'black'
set label 'measured min / max (3 repetitions)' at graph 0.02, first 3.2039 offset 0,0.6 font 'Sans,9'
plot 'scatter_dense_50kN.csv' using 2:(strcol(1) eq 'seed' ? $3 : NaN) with points pt 7 ps 0.7 lc rgb '#a0a0c0' title 'one seed', \
  '' using 2:(strcol(1) eq 'summary' ? $3 : NaN):4:5 with yerrorbars pt 5 ps 1.2 lw 2 lc rgb '#2040a0' title 'mean, min-max'
