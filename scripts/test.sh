#!/usr/bin/env bash
# Installs the packages, checks the C++ format (.clang-format), what git keeps (no file over
# 1 MiB, data/studies/ under 15 MB) and the layers (ARCHITECTURE.md), builds, and runs all CI
# test tiers (unit, physics, render, smoke, extremes, physics-run), then a short fuzz run of
# the parsers (clang, sanitizers).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/check_format.sh
bash scripts/check_sizes.sh
bash scripts/check_layers.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -LE long -j"$(nproc)"
bash scripts/fuzz.sh ci
