# Draws fit_single_35kN_16_seeds.png from fit_single_35kN_16_seeds.csv; edit and run `gnuplot fit_single_35kN_16_seeds.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'fit_single_35kN_16_seeds.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'single_35kN fit: E 43.6 GPa, sigma_w 349.4 MPa, Cw 0.3854; Bg measured 1.02 %, simulated 0.98 %' noenhanced
set xlabel 'compression u_z (mm)'
set ylabel 'P_z (kN)'
set key left top
plot 'fit_single_35kN_16_seeds.csv' using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max band', \
  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2.5 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'seed1' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 1 (Bg 0.41 %)', \
  '' using 2:(strcol(1) eq 'seed2' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 2 (Bg 1.02 %)', \
  '' using 2:(strcol(1) eq 'seed3' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 3 (Bg 1.02 %)', \
  '' using 2:(strcol(1) eq 'seed4' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 4 (Bg 0.61 %)', \
  '' using 2:(strcol(1) eq 'seed5' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 5 (Bg 1.02 %)', \
  '' using 2:(strcol(1) eq 'seed6' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 6 (Bg 1.42 %)', \
  '' using 2:(strcol(1) eq 'seed7' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 7 (Bg 1.02 %)', \
  '' using 2:(strcol(1) eq 'seed8' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 8 (Bg 1.22 %)', \
  '' using 2:(strcol(1) eq 'seed9' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 9 (Bg 1.42 %)', \
  '' using 2:(strcol(1) eq 'seed10' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 10 (Bg 1.83 %)', \
  '' using 2:(strcol(1) eq 'seed11' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 11 (Bg 1.22 %)', \
  '' using 2:(strcol(1) eq 'seed12' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 12 (Bg 0.61 %)', \
  '' using 2:(strcol(1) eq 'seed13' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 13 (Bg 0.81 %)', \
  '' using 2:(strcol(1) eq 'seed14' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 14 (Bg 0.81 %)', \
  '' using 2:(strcol(1) eq 'seed15' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 15 (Bg 0.61 %)', \
  '' using 2:(strcol(1) eq 'seed16' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 16 (Bg 0.61 %)'
