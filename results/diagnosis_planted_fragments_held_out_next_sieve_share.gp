# Draws diagnosis_planted_fragments_held_out_next_sieve_share.png from diagnosis_planted_fragments_held_out_next_sieve_share.csv; edit and run `gnuplot diagnosis_planted_fragments_held_out_next_sieve_share.gp`.
set terminal pngcairo size 1000,700 enhanced font 'Sans,11'
set output 'diagnosis_planted_fragments_held_out_next_sieve_share.png'
set datafile separator ','
set key autotitle columnhead noenhanced
set grid
set title 'held-out misfit (chi2) before and after fragments split: next_sieve_share' noenhanced font 'Sans,9'
set ylabel 'chi2 against the seed and repetition noise'
set style data histograms
set style histogram cluster gap 1
set style fill solid 0.6
set yrange [0:*]
set xtics noenhanced
plot 'diagnosis_planted_fragments_held_out_next_sieve_share.csv' using 2:xtic(1) title 'base fit' lc rgb '#808080', '' using 3 title 'extended fit' lc rgb '#30a050'
