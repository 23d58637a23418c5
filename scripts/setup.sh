#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs, only those that are missing.
set -euo pipefail
# The tool's argument parser and JSON reports (CLI11, nlohmann-json), the Python module (pybind11
# for /usr/bin/python3), its tests (pytest, meshio) and the Blender add-on's headless test
# (Debian's blender runs that same Python 3.11).
packages=(cmake g++ make libcgal-dev libboost-graph-dev libeigen3-dev libgmp-dev libmpfr-dev
          libgtest-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
          pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-meshio blender)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
