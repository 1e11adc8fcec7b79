#!/usr/bin/env bash
# Installs every Debian package that centrist's build, tests and benchmarks
# need, then configures and builds (Release) into ./build.
# Usage (as root on Debian 12): scripts/setup.sh [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev          # image I/O, resizing, drawing; cv::kmeans / cv::ml::SVM peers in benchmarks
  libeigen3-dev          # linear algebra, PCA
  libflann-dev liblz4-dev  # approximate nearest-codeword search for large codebooks
  libtbb-dev             # all parallelism
  libboost-serialization-dev  # versioned model files
  zlib1g-dev             # CRC-32 of model, codebook and feature files
  libcli11-dev           # command-line parsing
  nlohmann-json3-dev     # JSON reports
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev       # micro-benchmarks
  libvlfeat-dev libsvm-dev   # peers compared against in benchmarks/ only
  clang libclang-rt-14-dev   # libFuzzer targets
  python3-dev pybind11-dev python3-numpy  # the centrist Python module
  python3-pytest python3-sklearn           # its tests and centrist.sklearn
  libopenmpi-dev openmpi-bin               # the commands over MPI ranks (mpirun, srun)
)

if [ "$(id -u)" = 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${packages[@]}"
else
  echo "setup.sh: not root, skipping apt-get (needs: ${packages[*]})" >&2
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build -j "$(nproc)"
