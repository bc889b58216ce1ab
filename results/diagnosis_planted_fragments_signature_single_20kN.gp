# Draws diagnosis_planted_fragments_signature_single_20kN.png from diagnosis_planted_fragments_signature_single_20kN.csv; edit and run `gnuplot diagnosis_planted_fragments_signature_single_20kN.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'diagnosis_planted_fragments_signature_single_20kN.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'single_20kN: no misfit beyond the noise: the curve (chi2 2.38 on 10, p 0.99), Bg (z^2 0.13, p 0.72), the sieves (chi2 0.501 on 7, p 1)' noenhanced font 'Sans,8'
set ylabel 'z = (simulated - measured) / noise'
set style fill solid 0.6
set boxwidth 0.7
set xtics rotate by -60 noenhanced
set yrange [*:*]
set key off
plot 'diagnosis_planted_fragments_signature_single_20kN.csv' using 0:2:xtic(1) with boxes lc rgb '#4070b0', 2 with lines dt 2 lc rgb '#c03030', -2 with lines dt 2 lc rgb '#c03030'
