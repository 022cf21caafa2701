#!/bin/bash
# The stopping-rule study: accuracy-driven runs of the quickstart's slab at 24 seeds with a
# target of 0.3 deg on the middle angle and 24 more at 0.1 deg, against fixed-length runs (1
# revolution of transient, 4 averaged) at 8 other seeds, whose mean is the truth the coverage
# is counted against. Usage: run.sh [REPOSE] [BATCH]   (BATCH: fixed, accuracy or
# accuracy_fine; all three by default; resumable: a finished run is skipped)
set -u
here=$(cd "$(dirname "$0")" && pwd)
repose=${1:-$here/../../../build/repose}
mkdir -p "$here/runs"
run() {  # scene seed
    local dir="$here/runs/${1}_seed$2"
    [ -f "$dir/result.json" ] && return 0
    "$repose" run "$here/scene_$1.json" --set seed=$2 --out "$dir" --force --threads 1 > "$dir.log" 2>&1 || echo "run $1 seed $2 failed (see $dir.log)"
}
batch=${2:-all}
if [ "$batch" = all ] || [ "$batch" = fixed ]; then for s in $(seq 201 208); do run fixed $s; done; fi
if [ "$batch" = all ] || [ "$batch" = accuracy ]; then for s in $(seq 101 124); do run accuracy $s; done; fi
if [ "$batch" = all ] || [ "$batch" = accuracy_fine ]; then for s in $(seq 301 324); do run accuracy_fine $s; done; fi
