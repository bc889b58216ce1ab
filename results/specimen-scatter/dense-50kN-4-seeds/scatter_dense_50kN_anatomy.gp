# Draws scatter_dense_50kN_anatomy.png from scatter_dense_50kN_anatomy.csv; edit and run `gnuplot scatter_dense_50kN_anatomy.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'scatter_dense_50kN_anatomy.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set terminal pngcairo size 1400,560 noenhanced font 'Sans,10'
set output 'scatter_dense_50kN_anatomy.png'
set multiplot layout 1,2 title 'dense_50kN, 4 seeds (both): deviation from the mean curve, median over 4 triples 18 % (15-21 %)'
set xlabel 'compression (mm)'
set ylabel 'force (kN)'
set key off
plot for [k=1:4] 'scatter_dense_50kN_anatomy.csv' using 3:(strcol(1) eq 'curve' && $2 == k ? $4 : NaN) with lines lw 1.5 title sprintf('seed %d', k)
set xlabel 'top protrusion above the median surface (mm)'
set ylabel 'compression at Pmax (mm)'
plot 'scatter_dense_50kN_anatomy.csv' using 5:(strcol(1) eq 'seed' ? $6 : NaN) with points pt 7 ps 1.2 lc rgb '#2040a0'
unset multiplot
