#!/usr/bin/env bash
# Continues the paper-scale speed-accuracy study where the last working session left it
# (a session's end kills its processes; each run then resumes from its last checkpoint,
# at most 5 minutes old): the reference run on one core, the other runs of
# configs/figures/tradeoff.json on the other. Run from anywhere in the checkout:
#   data/studies/paper_reference/continue.sh
# Both run with one build of revision ab25027, kept in build-study/ (built here the first
# time): the figure set's cache keys include the revision of the code that decides results,
# so a build of a later engine would start its runs afresh. A job already running is left
# alone. Both run at nice 19: they take only the CPU that other work leaves.
# Logs: runs/paper_reference.log, runs/tradeoff.log.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
study_rev=ab25027
bin=build-study/build/repose
if ! [ -x "$bin" ]; then
  [ -d build-study/src ] || git worktree add -f build-study/src "$study_rev"
  cmake -S build-study/src -B build-study/build -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build build-study/build -j"$(nproc)" --target repose > /dev/null
fi
running() { pgrep -f -- "$1" > /dev/null; }
if ! running "run --resume runs/paper_reference"; then
  [ -f runs/paper_reference/checkpoint/state.ckpt ] || { echo "no checkpoint in runs/paper_reference" >&2; exit 1; }
  echo "--- resume $(date -u '+%F %T') with $("$bin" --version)" >> runs/paper_reference.log
  setsid nohup nice -n 19 "$bin" run --resume runs/paper_reference --threads 1 --checkpoint-every-minutes 5 \
    --progress-every-minutes 10 >> runs/paper_reference.log 2>&1 < /dev/null &
  echo "resumed the reference run (runs/paper_reference.log)"
fi
if ! running "figures configs/figures/tradeoff.json"; then
  mkdir -p runs/tradeoff
  echo "--- $(date -u '+%F %T') with $("$bin" --version)" >> runs/tradeoff.log
  setsid nohup nice -n 19 "$bin" figures configs/figures/tradeoff.json --out runs/tradeoff/out --cache runs/tradeoff/cache \
    --jobs 1 --checkpoint-every-minutes 5 >> runs/tradeoff.log 2>&1 < /dev/null &
  echo "continued the tradeoff set (runs/tradeoff.log)"
fi
