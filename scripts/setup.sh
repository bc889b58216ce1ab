#!/usr/bin/env bash
# Installs every Debian 12 package ugmcalib needs to build, test and draw its figures.
# Idempotent: packages already present are left alone. Runs apt-get as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev        # linear algebra
  libnlopt-dev libnlopt-cxx-dev   # optimisation
  libgsl-dev           # quadrature, random numbers, distributions
  nlohmann-json3-dev   # JSON
  libsqlite3-dev sqlite3          # run database
  libssl-dev           # SHA-256 content hashes (OpenSSL)
  catch2               # tests (v2)
  libcli11-dev         # command line
  libopenmpi-dev openmpi-bin      # studies over MPI ranks (mpirun)
  gnuplot-nox          # figures (PNG via pngcairo)
  # OpenMP comes with g++ (libgomp).
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
