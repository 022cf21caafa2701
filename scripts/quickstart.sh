#!/usr/bin/env bash
# Installs the packages, builds, and runs the main job: the quick figure set (the paper's three
# main plots: Theta(Omega) of the calibrated seeds in the paper's drum, Theta(d) and zeta/R at a small scale; the figure set about 4 minutes on 2 cores, the install and build about 5 more).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/repose figures configs/figures/quick.json --out runs/quick
echo "report: runs/quick/report.html (open it in a browser; also report.md and values.json)"
echo "one scene on its own: ./build/repose run configs/examples/quickstart.json --out runs/quickstart"
