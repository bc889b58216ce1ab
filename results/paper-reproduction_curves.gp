# Draws paper-reproduction_curves.png from paper-reproduction_curves.csv; edit and run `gnuplot paper-reproduction_curves.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'paper-reproduction_curves.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set terminal pngcairo size 1120,840 font 'Sans,10'
set output 'paper-reproduction_curves.png'
set multiplot layout 2,2
set xlabel 'compression u_z (mm)'
set ylabel 'P_z (kN)'
set key left top
set title 'single_20kN: rms error 8 %, 8 seeds' noenhanced
plot 'paper-reproduction_curves.csv' using 2:(strcol(1) eq 'single_20kN' ? $4 : NaN):(strcol(1) eq 'single_20kN' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max', \
  '' using 2:(strcol(1) eq 'single_20kN' ? $3 : NaN) with lines lw 2 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'single_20kN' ? $6 : NaN) with lines lw 2 dt 2 lc rgb '#c03030' title 'simulated mean'
set title 'single_35kN: rms error 11 %, 8 seeds' noenhanced
plot 'paper-reproduction_curves.csv' using 2:(strcol(1) eq 'single_35kN' ? $4 : NaN):(strcol(1) eq 'single_35kN' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max', \
  '' using 2:(strcol(1) eq 'single_35kN' ? $3 : NaN) with lines lw 2 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'single_35kN' ? $6 : NaN) with lines lw 2 dt 2 lc rgb '#c03030' title 'simulated mean'
set title 'dense_35kN: rms error 14 %, 2 seeds' noenhanced
plot 'paper-reproduction_curves.csv' using 2:(strcol(1) eq 'dense_35kN' ? $4 : NaN):(strcol(1) eq 'dense_35kN' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max', \
  '' using 2:(strcol(1) eq 'dense_35kN' ? $3 : NaN) with lines lw 2 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'dense_35kN' ? $6 : NaN) with lines lw 2 dt 2 lc rgb '#c03030' title 'simulated mean'
set title 'dense_50kN: rms error 9 %, 2 seeds' noenhanced
plot 'paper-reproduction_curves.csv' using 2:(strcol(1) eq 'dense_50kN' ? $4 : NaN):(strcol(1) eq 'dense_50kN' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max', \
  '' using 2:(strcol(1) eq 'dense_50kN' ? $3 : NaN) with lines lw 2 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'dense_50kN' ? $6 : NaN) with lines lw 2 dt 2 lc rgb '#c03030' title 'simulated mean'
unset multiplot
