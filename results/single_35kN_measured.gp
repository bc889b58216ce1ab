# Draws single_35kN_measured.png from single_35kN_measured.csv; edit and run `gnuplot single_35kN_measured.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'single_35kN_measured.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'single_35kN: measured repetitions and their band (compliance-corrected)' noenhanced
set xlabel 'compression u_z (mm)'
set ylabel 'P_z (kN)'
set key left top
plot 'single_35kN_measured.csv' using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#4060a0' title 'min-max band', \
  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2 lc rgb '#203060' title 'mean', \
  '' using 2:(strcol(1) eq 'repetition_1' ? $3 : NaN) with lines lw 1 title 'r1 (Bg 0.61 %)', \
  '' using 2:(strcol(1) eq 'repetition_2' ? $3 : NaN) with lines lw 1 title 'r2 (Bg 2.85 %)', \
  '' using 2:(strcol(1) eq 'repetition_3' ? $3 : NaN) with lines lw 1 title 'r3 (Bg 1.63 %)'
