# Draws validation_heldout_single_20kN.png from validation_heldout_single_20kN.csv; edit and run `gnuplot validation_heldout_single_20kN.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'validation_heldout_single_20kN.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'single_20kN, held out: curve error max 15.2 % (rms 10.3 %), 100 % inside the band; Bg simulated 0.10 % [0.00, 0.20], measured 0.27 %' noenhanced font 'Sans,9'
set xlabel 'compression u_z (mm)'
set ylabel 'P_z (kN)'
set key left top
plot 'validation_heldout_single_20kN.csv' using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max band', \
  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2.5 lc rgb 'black' title 'measured mean', \
  '' using 2:(strcol(1) eq 'simulated_mean' ? $3 : NaN) with lines lw 2.5 dt 2 lc rgb '#c03030' title 'simulated mean (2 seeds)', \
  '' using 2:(strcol(1)[1:4] eq 'seed' ? $3 : NaN) with lines lw 0.8 lc rgb '#e0a0a0' title 'simulated seeds'
