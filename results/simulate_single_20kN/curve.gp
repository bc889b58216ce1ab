# Draws curve.png from curve.csv; edit and run `gnuplot curve.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'curve.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'single_20kN: P_z(u_z), Bg 0.20 %, 492 particles' noenhanced
set xlabel 'compression u_z (mm)'
set ylabel 'head force P_z (kN)'
plot 'curve.csv' using 1:2 with lines lw 2 title 'DEM'
