# Draws all_curves.png from all_curves.csv; edit and run `gnuplot all_curves.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'all_curves.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'The four experiments, paper parameters, seed 1' noenhanced
set xlabel 'compression u_z (mm)'
set ylabel 'head force P_z (kN)'
set key left top
plot 'all_curves.csv' using 1:2 with lines lw 2 title 'single_20kN', 'all_curves.csv' using 3:4 with lines lw 2 title 'single_35kN', 'all_curves.csv' using 5:6 with lines lw 2 title 'dense_35kN', 'all_curves.csv' using 7:8 with lines lw 2 title 'dense_50kN'
