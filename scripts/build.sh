#!/usr/bin/env bash
# Configures and builds boneless (Release) in ./build. Extra arguments go to CMake configure.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BONELESS_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=${BONELESS_BUILD_TYPE:-Release} "$@"
cmake --build "$build_dir" -j"$(nproc)"
