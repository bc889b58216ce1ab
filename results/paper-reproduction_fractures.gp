# Draws paper-reproduction_fractures.png from paper-reproduction_fractures.csv; edit and run `gnuplot paper-reproduction_fractures.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'paper-reproduction_fractures.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set terminal pngcairo size 1200,480 font 'Sans,10'
set output 'paper-reproduction_fractures.png'
set multiplot layout 1,2
set title 'Fractured particles by height' noenhanced
set xlabel 'share of the fractured particles (%)'
set ylabel 'relative height z / H (0: plate, 1: head)'
set yrange [0:1]
set key right bottom
plot 'paper-reproduction_fractures.csv' using (strcol(1) eq 'height' && strcol(2) eq 'single_20kN' ? $5 : NaN):4 with linespoints lw 2 pt 7 title 'single_20kN' noenhanced, 'paper-reproduction_fractures.csv' using (strcol(1) eq 'height' && strcol(2) eq 'single_35kN' ? $5 : NaN):4 with linespoints lw 2 pt 7 title 'single_35kN' noenhanced, 'paper-reproduction_fractures.csv' using (strcol(1) eq 'height' && strcol(2) eq 'dense_35kN' ? $5 : NaN):4 with linespoints lw 2 pt 7 title 'dense_35kN' noenhanced, 'paper-reproduction_fractures.csv' using (strcol(1) eq 'height' && strcol(2) eq 'dense_50kN' ? $5 : NaN):4 with linespoints lw 2 pt 7 title 'dense_50kN' noenhanced
set title 'Fractured volume by size class (graded experiments; dashed: share of the specimen)' noenhanced font 'Sans,9'
set xlabel 'size class: retained on sieve (mm)'
set ylabel 'share of the volume (%)'
set autoscale y
set logscale x 2
set key left top
plot 'paper-reproduction_fractures.csv' using 4:(strcol(1) eq 'size' && strcol(2) eq 'dense_35kN' && $4 > 0 ? $5 : NaN) with linespoints lw 2 pt 7 title 'dense_35kN fractured' noenhanced, '' using 4:(strcol(1) eq 'size' && strcol(2) eq 'dense_35kN' && $4 > 0 ? $6 : NaN) with linespoints lw 1 dt 2 pt 4 lc rgb 'black' title 'specimen (dense_35kN)' noenhanced, 'paper-reproduction_fractures.csv' using 4:(strcol(1) eq 'size' && strcol(2) eq 'dense_50kN' && $4 > 0 ? $5 : NaN) with linespoints lw 2 pt 7 title 'dense_50kN fractured' noenhanced
unset multiplot
