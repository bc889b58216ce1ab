#!/usr/bin/env bash
# Inputs that other people's files can hold and that must neither reach a shell, nor block, nor
# crash, nor write outside the output folder (issue 13). One mode per promise.
# usage: hostile_inputs_test.sh MODE UGMCALIB FIXTURES_DIR WORK_DIR
set -u
mode=$1; cli=$2; fixtures=$3; work=$4
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
no_pwned() { local found; found=$(find "$work" -name 'PWNED*'); [ -z "$found" ] || fail "a data file ran a command: $found"; }

case $mode in
gnuplot_text)
  # Repetition ids written to break out of a gnuplot string (quotes, backquotes, system(), a newline
  # with a new `set output`, $(...), @macros) are drawn as titles and run nothing.
  cp -r "$fixtures/hostile_text" data
  "$cli" experiments show data --plot plots/band.png > show.out 2>&1 || fail "show --plot: $(cat show.out)"
  [ -s plots/band.png ] || fail "no plot drawn"
  [ -s plots/band.gp ] && [ -s plots/band.csv ] || fail "no script or data beside the plot"
  grep -q "title 'r1’ ; system(\"touch PWNED_quote\") ; ’" plots/band.gp || fail "the quote in an id is not an apostrophe inside one gnuplot string: $(grep r1 plots/band.gp)"
  grep -q "r3?set output" plots/band.gp || fail "the newline in an id was not neutralised"
  ! grep -q "PWNED" plots/band.csv || fail "an id reached the CSV"
  no_pwned
  # gnuplot ran in the plot folder: run the script by hand there too, as a user restyling would.
  (cd plots && gnuplot band.gp) || fail "the script does not run by hand"
  no_pwned
  echo "5 hostile ids drawn as titles, nothing run" ;;
path_id)
  # An experiment id that would leave --out is refused before any study or file.
  "$cli" scatter --experiment "$fixtures/bad/id_escapes" --seeds 2 --db runs.sqlite --out out/a/b > s.out 2>&1 && fail "scatter accepted the id"
  grep -q "field 'id'" s.out || fail "the message does not name the field: $(cat s.out)"
  [ -z "$(find "$work" -name '*escaped*')" ] || fail "a file was written from the id"
  [ ! -e runs.sqlite ] || fail "the run database was touched for a dataset that failed to load"
  echo "refused: $(head -c 120 s.out)" ;;
fifo)
  # A FIFO named as a curve, and a symlink loop among the experiments: refused by name, nothing blocks.
  mkdir root
  cp -r "$fixtures/hostile_text" root/good
  sed -i 's/"id": "hostile_text"/"id": "good"/' root/good/experiment.json
  cp -r root/good root/fifo_curve
  sed -i 's/"id": "good"/"id": "fifo_curve"/' root/fifo_curve/experiment.json
  rm root/fifo_curve/r2_curve.csv; mkfifo root/fifo_curve/r2_curve.csv
  ln -s loop root/loop
  timeout 30 "$cli" experiments show root/fifo_curve > show.out 2>&1; rc=$?
  [ $rc -eq 1 ] || fail "show on a FIFO curve: exit $rc, expected 1: $(cat show.out)"
  grep -q "r2_curve.csv: not a regular file (a FIFO)" show.out || fail "the FIFO is not named: $(cat show.out)"
  timeout 30 "$cli" experiments list --experiments-root root > list.out 2>&1; rc=$?
  [ $rc -eq 1 ] || fail "list: exit $rc, expected 1 (two bad entries): $(cat list.out)"
  grep -q "^good " list.out || fail "the good experiment is not listed: $(cat list.out)"
  grep -q "root/loop: cannot be read" list.out || fail "the symlink loop is not reported: $(cat list.out)"
  grep -q "not a regular file (a FIFO)" list.out || fail "the FIFO experiment is not reported: $(cat list.out)"
  echo "FIFO and symlink loop reported, good experiment listed" ;;
bom_and_long_line)
  # A UTF-8 byte-order mark (and CRLF) loads; a 5 MB line gets a short message.
  cp -r "$fixtures/hostile_text" data
  printf '\xef\xbb\xbfdisplacement_mm,force_kN\r\n0.000,1.000\r\n0.500,3.000\r\n' > data/r1_curve.csv
  "$cli" experiments show data --json > bom.out 2>&1 || fail "a BOM curve was refused: $(head -c 300 bom.out)"
  grep -q '"peak_force_kN": 3' bom.out || fail "the BOM curve did not load its rows"
  { printf 'displacement_mm,force_kN\n0.000,1.000\n'; head -c 5000000 /dev/zero | tr '\0' 'x'; printf '\n'; } > data/r1_curve.csv
  "$cli" experiments show data > long.out 2>&1 && fail "the 5 MB line was accepted"
  size=$(wc -c < long.out)
  [ "$size" -lt 1000 ] || fail "the message is $size bytes long"
  grep -q "r1_curve.csv: line 3: 'xxxx.*(5000000 characters)' has 1 fields" long.out || fail "unexpected message: $(cat long.out)"
  echo "BOM loaded; 5 MB line refused in $size bytes" ;;
compliance_warning)
  # A compliance far above any machine's loads, with a warning naming the field and the value.
  cp -r "$fixtures/hostile_text" data
  sed -i 's/"machine_compliance_mm_per_N": 8.22e-06/"machine_compliance_mm_per_N": 0.002/' data/experiment.json
  grep -q '"machine_compliance_mm_per_N": 0.002' data/experiment.json || fail "fixture edit failed"
  "$cli" experiments show data > w.out 2>&1 || fail "show: $(cat w.out)"
  grep -q "warning: .*field 'test.machine_compliance_mm_per_N': value 0.002 mm/N is above 0.0001 mm/N" w.out || fail "no warning: $(cat w.out)"
  echo "warned" ;;
*) fail "unknown mode $mode" ;;
esac
