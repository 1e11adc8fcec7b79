#!/usr/bin/env bash
# Proves the installed package works for an outside project: installs the
# build into a temporary prefix, builds examples/consumer against it with
# find_package(centrist), and runs its self-test.
# Usage: scripts/check_consumer.sh [build-dir (default build)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S examples/consumer -B "$prefix/consumer-build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$prefix/consumer-build"
"$prefix/consumer-build/classify" --self-test
