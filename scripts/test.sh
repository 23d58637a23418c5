#!/usr/bin/env bash
# Quick start 2: set up, build everything (Release), run all tests with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ ! -d ../shared/meshes ]; then
  echo "test: ../shared/meshes is missing; the tests on real meshes will fail" >&2
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
cd build
ctest --output-on-failure -j"$(nproc)"
