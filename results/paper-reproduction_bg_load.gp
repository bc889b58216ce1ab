# Draws paper-reproduction_bg_load.png from paper-reproduction_bg_load.csv; edit and run `gnuplot paper-reproduction_bg_load.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'paper-reproduction_bg_load.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'Bg against the load: measured and simulated tests at their Pmax, and the Bg reached during the most loaded test' noenhanced font 'Sans,9'
set xlabel 'load P (kN)'
set ylabel 'Bg (%)'
set key left top
set xrange [0:*]
set offsets 0, 1, 0, 0
plot 'paper-reproduction_bg_load.csv' using 3:(strcol(2) eq 'dense (graded)' && strcol(1) eq 'measured' ? $4 : NaN):5:6 with yerrorbars pt 7 ps 1.4 lc rgb '#1f5fa0' title 'dense (graded) measured (mean, min-max)', \
  '' using 3:(strcol(2) eq 'dense (graded)' && strcol(1) eq 'simulated' ? $4 : NaN):5:6 with yerrorbars pt 4 ps 1.6 lc rgb '#1f5fa0' title 'dense (graded) simulated (seeds)', \
  '' using 3:(strcol(2) eq 'dense (graded)' && strcol(1) eq 'history' ? $4 : NaN) with lines lw 1.5 dt 2 lc rgb '#1f5fa0' title 'dense (graded) Bg reached during dense_50kN' noenhanced, \
  'paper-reproduction_bg_load.csv' using 3:(strcol(2) eq 'single size' && strcol(1) eq 'measured' ? $4 : NaN):5:6 with yerrorbars pt 7 ps 1.4 lc rgb '#c03030' title 'single size measured (mean, min-max)', \
  '' using 3:(strcol(2) eq 'single size' && strcol(1) eq 'simulated' ? $4 : NaN):5:6 with yerrorbars pt 4 ps 1.6 lc rgb '#c03030' title 'single size simulated (seeds)', \
  '' using 3:(strcol(2) eq 'single size' && strcol(1) eq 'history' ? $4 : NaN) with lines lw 1.5 dt 2 lc rgb '#c03030' title 'single size Bg reached during single_35kN' noenhanced
