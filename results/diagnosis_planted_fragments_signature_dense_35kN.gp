# Draws diagnosis_planted_fragments_signature_dense_35kN.png from diagnosis_planted_fragments_signature_dense_35kN.csv; edit and run `gnuplot diagnosis_planted_fragments_signature_dense_35kN.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'diagnosis_planted_fragments_signature_dense_35kN.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'dense_35kN: no misfit beyond the noise: the curve (chi2 0.896 on 10, p 1), Bg (z^2 3.91, p 0.048), the sieves (chi2 11 on 9, p 0.27)' noenhanced font 'Sans,8'
set ylabel 'z = (simulated - measured) / noise'
set style fill solid 0.6
set boxwidth 0.7
set xtics rotate by -60 noenhanced
set yrange [*:*]
set key off
plot 'diagnosis_planted_fragments_signature_dense_35kN.csv' using 0:2:xtic(1) with boxes lc rgb '#4070b0', 2 with lines dt 2 lc rgb '#c03030', -2 with lines dt 2 lc rgb '#c03030'
