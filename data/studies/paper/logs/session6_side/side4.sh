#!/bin/bash
# Side session beside campaign10 (same cache; the runner's locks keep each run to one session):
# fig. fit's three fastest balanced middle slabs (23.9, 28.6, 31.0 rpm).
# and the gravity table's balanced slabs, so that the middle angles of the new plan are measured
# this session. fig. profile is in the call only for the adoption check (its kept verification).
cd /work/main
BIN=runs/bin/repose-78b0b4c
echo "=== $(date -u +%FT%TZ) start"
nice -n 10 $BIN figures runs/side2/side_fit_middle.json \
  configs/figures/paper_fig_profile.json \
  --out runs/side2/out4 --cache data/studies/paper/cache --jobs 1 --adopt-revision 6d264abda1d5220e
echo "=== $(date -u +%FT%TZ) rc=$?"
