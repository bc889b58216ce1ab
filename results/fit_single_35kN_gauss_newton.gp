# Draws fit_single_35kN_gauss_newton.png from fit_single_35kN_gauss_newton.csv; edit and run `gnuplot fit_single_35kN_gauss_newton.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'fit_single_35kN_gauss_newton.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'single_35kN fit: E 40.19 GPa, sigma_w 343.7 MPa, Cw 0.3902; Bg measured 1.02 %, simulated 1.02 %' noenhanced
set xlabel 'compression u_z (mm)'
set ylabel 'P_z (kN)'
set key left top
plot 'fit_single_35kN_gauss_newton.csv' using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max band', \
  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2.5 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'seed1' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 1 (Bg 0.41 %)', \
  '' using 2:(strcol(1) eq 'seed2' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 2 (Bg 1.02 %)', \
  '' using 2:(strcol(1) eq 'seed3' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 3 (Bg 1.22 %)', \
  '' using 2:(strcol(1) eq 'seed4' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 4 (Bg 0.61 %)', \
  '' using 2:(strcol(1) eq 'seed5' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 5 (Bg 1.02 %)', \
  '' using 2:(strcol(1) eq 'seed6' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 6 (Bg 1.42 %)', \
  '' using 2:(strcol(1) eq 'seed7' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 7 (Bg 1.22 %)', \
  '' using 2:(strcol(1) eq 'seed8' ? $3 : NaN) with lines lw 1.5 title 'fitted, seed 8 (Bg 1.22 %)'
