#!/usr/bin/env bash
# Continues the paper-scale speed-accuracy study where the last working session left it:
# the reference run on one core, the other runs of configs/figures/tradeoff.json on the
# other, and the reference on both once the set is done (a watcher started here moves it
# when that happens mid-session). A session's end kills its processes, and a new session may start from a fresh
# clone with no runs/ at all, so the runs' state lands in git (save.sh, at every stop) and
# is put back here when runs/ lacks it. Each run then resumes from its last checkpoint.
# Run from anywhere in the checkout:
#   data/studies/paper_reference/continue.sh
# Both run with one build of revision $study_rev, kept in build-study/ (built here the
# first time): the figure set's cache keys include the revision of the code that decides
# results, so a build of a later engine would start its runs afresh. A job already running
# is left alone. Both run at nice 19: they take only the CPU that other work leaves.
# Logs: runs/paper_reference.log, runs/tradeoff.log.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
source data/studies/paper_reference/study.sh
bin=$study_bin

bash data/studies/paper_reference/restore.sh

if ! [ -x "$bin" ]; then
  bash scripts/setup.sh
  [ -d build-study/src ] || git worktree add -f build-study/src "$study_rev"
  cmake -S build-study/src -B build-study/build -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build build-study/build -j"$(nproc)" --target repose > /dev/null
fi
running() { pgrep -f -- "$1" > /dev/null; }
# setsid gives each job its own autogroup, and the kernel shares the CPU between autogroups
# before nice counts: a nice-19 job in its own group still takes half the machine from a
# build. The group's own nice value makes it yield (written once setsid has made the group).
yield_cpu() { sleep 1; echo 19 > "/proc/$1/autogroup" 2>/dev/null || true; }
set_done() { ! set_left > /dev/null; }
# The reference takes one core while the set runs on the other, both once the set is done.
start_reference() {
  local threads=$1
  if [ -f runs/paper_reference/result.json ]; then
    echo "the reference run is finished (runs/paper_reference/result.json)"
  elif [ -f runs/paper_reference/checkpoint/state.ckpt ]; then
    echo "--- resume $(date -u '+%F %T') with $("$bin" --version), $threads thread(s)" >> runs/paper_reference.log
    setsid nohup nice -n 19 "$bin" run --resume runs/paper_reference --threads "$threads" --checkpoint-every-minutes 5 \
      --progress-every-minutes 10 >> runs/paper_reference.log 2>&1 < /dev/null &
    yield_cpu $!
    echo "resumed the reference run on $threads thread(s) (runs/paper_reference.log)"
  else
    mkdir -p runs
    echo "--- start $(date -u '+%F %T') with $("$bin" --version), $threads thread(s)" >> runs/paper_reference.log
    setsid nohup nice -n 19 "$bin" run data/studies/paper_reference/scene.json --out runs/paper_reference --threads "$threads" \
      --checkpoint-every-minutes 5 --progress-every-minutes 10 >> runs/paper_reference.log 2>&1 < /dev/null &
    yield_cpu $!
    echo "started the reference run on $threads thread(s) (runs/paper_reference.log)"
  fi
}
# Run in the background by the first call: once the set's process has gone and its points
# are all done, stop the one-thread reference (SIGTERM checkpoints it) and resume it on two.
if [ "${1:-}" = --after-set ]; then
  while running "figures configs/figures/tradeoff.json"; do sleep 60; done
  set_done || exit 0
  pid=$(pgrep -f -- "run --resume runs/paper_reference --threads 1") || exit 0
  kill -TERM "$pid"
  while kill -0 "$pid" 2> /dev/null; do sleep 5; done
  start_reference 2
  exit 0
fi
if ! running "run .*runs/paper_reference"; then
  if set_done; then start_reference 2; else start_reference 1; fi
fi
if ! running "figures configs/figures/tradeoff.json"; then
  mkdir -p runs/tradeoff
  echo "--- $(date -u '+%F %T') with $("$bin" --version)" >> runs/tradeoff.log
  setsid nohup nice -n 19 "$bin" figures configs/figures/tradeoff.json --out runs/tradeoff/out --cache runs/tradeoff/cache \
    --jobs 1 --checkpoint-every-minutes 5 >> runs/tradeoff.log 2>&1 < /dev/null &
  yield_cpu $!
  echo "continued the tradeoff set (runs/tradeoff.log)"
fi
if ! set_done && ! running "continue.sh --after-set"; then
  setsid nohup bash data/studies/paper_reference/continue.sh --after-set > /dev/null 2>&1 < /dev/null &
  echo "the reference moves to two threads when the set is done"
fi
