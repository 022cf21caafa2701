#!/bin/bash
# Session 7 side process, after side_c.sh (the seeds) ends: the wall-friction set again, now with 2.5 mm.
cd /work/main
while kill -0 5460 2>/dev/null; do sleep 20; done
BIN=runs/bin/repose-09c7547
echo "=== $(date -u +%FT%TZ) start"
nice -n 5 $BIN figures configs/figures/paper_wall_friction.json configs/figures/paper_fig_profile.json \
  --out data/studies/paper --cache data/studies/paper/cache --jobs 1 --adopt-revision 6d264abda1d5220e
echo "=== $(date -u +%FT%TZ) rc=$?"
