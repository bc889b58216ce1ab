# Draws diagnosis_planted_fragments_screening.png from diagnosis_planted_fragments_screening.csv; edit and run `gnuplot diagnosis_planted_fragments_screening.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'diagnosis_planted_fragments_screening.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'score statistics at the fit; dashed: the alarm threshold of the strongest (Holm over 16 tests)' noenhanced font 'Sans,9'
set ylabel 'LM (chi-square, 1 dof)'
set style fill solid 0.6
set boxwidth 0.7
set xtics rotate by -30 noenhanced
set key off
set yrange [0:*]
plot 'diagnosis_planted_fragments_screening.csv' using 0:2:xtic(1) with boxes lc rgb '#4070b0', 8.73301 with lines dt 2 lw 2 lc rgb '#c03030'
