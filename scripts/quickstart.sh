#!/usr/bin/env bash
# Installs the packages, builds, and runs the bundled default example.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/repose run configs/examples/quickstart.json --out runs/quickstart
echo "results: runs/quickstart/result.json; images and an end-cap video: runs/quickstart/renders/;"
echo "snapshots: runs/quickstart/snapshots.pvd (open in ParaView)"
