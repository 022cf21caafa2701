#!/bin/bash
# Session 7 side process: the wall-friction sensitivity set (configs/figures/paper_wall_friction.json) on the campaign's cache.
cd /work/main
BIN=runs/bin/repose-6c260d3
echo "=== $(date -u +%FT%TZ) start"
nice -n 5 $BIN figures configs/figures/paper_wall_friction.json configs/figures/paper_fig_profile.json \
  --out data/studies/paper --cache data/studies/paper/cache --jobs 1 --adopt-revision 6d264abda1d5220e
echo "=== $(date -u +%FT%TZ) rc=$?"
