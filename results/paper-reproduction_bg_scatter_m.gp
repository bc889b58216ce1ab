# Draws paper-reproduction_bg_scatter_m.png from paper-reproduction_bg_scatter_m.csv; edit and run `gnuplot paper-reproduction_bg_scatter_m.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'paper-reproduction_bg_scatter_m.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'Seed scatter of Bg against the Weibull modulus m (single_35kN, 8 strength seeds each)' noenhanced
set xlabel 'm'
set ylabel 'Bg (%)'
set y2label 'sd of Bg (percentage points)'
set y2tics
set ytics nomirror
set key right top
set offsets 0.3, 0.3, 0, 0
plot 'paper-reproduction_bg_scatter_m.csv' using 1:(strcol(3) eq 'seed' ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#1f5fa0' title 'Bg of each seed', \
  '' using 1:(strcol(3) eq 'sd' ? $2 : NaN) axes x1y2 with linespoints pt 5 ps 1.5 lw 2 lc rgb '#c03030' title 'sd (right axis)'
