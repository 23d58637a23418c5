#!/usr/bin/env bash
# Quick start 1: set up, build Release, run the command-line tool's demo on a generated mesh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --target quad_mesh_structure -j"$(nproc)"
mkdir -p build/demo
build/bin/quad_mesh_structure demo --output-dir build/demo
