#!/usr/bin/env bash
# Rewrites the image-test baselines in tests/baselines/ from the current renderer, on
# purpose: look at the new images (and git diff --stat) before committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)" --target repose_tests
REPOSE_UPDATE_BASELINES=1 ./build/tests/repose_tests "views match their baselines"
REPOSE_UPDATE_BASELINES=1 ./build/tests/repose_tests "figure charts match their baselines"
ls -l tests/baselines/
