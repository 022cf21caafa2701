#!/bin/bash
# Session 7 side process, after side.sh (the wall-friction set) ends: the seed study
# (configs/figures/paper_seeds.json): 8 seeds of the fast slab and 3 of the balanced one at 2.5 mm, 2 rad/s.
cd /work/main
# a second process on the same pool (the runner's locks give it other runs)
BIN=runs/bin/repose-09c7547
echo "=== $(date -u +%FT%TZ) start"
nice -n 5 $BIN figures configs/figures/paper_seeds.json configs/figures/paper_fig_profile.json \
  --out data/studies/paper --cache data/studies/paper/cache --jobs 1 --adopt-revision 6d264abda1d5220e
echo "=== $(date -u +%FT%TZ) rc=$?"
