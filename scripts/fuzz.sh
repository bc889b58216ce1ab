#!/usr/bin/env bash
# Fuzzes the readers of other people's files (the experiment loader and the curve CSV parser) with
# libFuzzer under AddressSanitizer and UndefinedBehaviorSanitizer, for a fixed time budget.
# usage: scripts/fuzz.sh [SECONDS]   (default 600; not part of CI)
# Seeds: bench/fuzz/corpus (one file per fixture: experiment.json, a line "===", the curve CSV).
# New inputs the fuzzer finds go to build-fuzz/corpus; a crash is written as build-fuzz/crash-*
# and the script exits non-zero. It prints the machine and the executions run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
packages=(clang libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DUGM_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz --target fuzz_experiment_loader -j2
mkdir -p build-fuzz/corpus
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; budget ${seconds} s"
cd build-fuzz
# -timeout: an input that takes more than 10 s is a hang; -rss_limit_mb: one that grows memory past
# 2 GB is a finding too.
set +e
./bench/fuzz_experiment_loader -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -print_final_stats=1 corpus ../bench/fuzz/corpus 2>&1 | tee fuzz.log | grep -E "^#[0-9]+ +(pulse|DONE)|Done|ERROR|stat::"
status=${PIPESTATUS[0]}
set -e
grep -q "ERROR: libFuzzer\|ERROR: AddressSanitizer\|runtime error" fuzz.log && { echo "fuzz: finding, see build-fuzz/fuzz.log"; exit 1; }
exit "$status"
