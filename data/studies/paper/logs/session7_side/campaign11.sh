#!/bin/bash
# Session driver: build 6c260d3 pinned (report-only changes since 78b0b4c) (results revision a4c91efaba224c55): the plan with balanced middle slabs (167 runs and beds)
# campaign's cache (revision 6d264abda1d5220e) through the product's adoption check.
# fig. angle first so its 1 mm end cap (about 4 core-hours) starts at the session's beginning.
cd /work/main
BIN=runs/bin/repose-6c260d3
echo "=== $(date -u +%FT%TZ) start"
nice -n 10 $BIN figures configs/figures/paper_fig_angle.json configs/figures/paper_fig_range.json \
  configs/figures/paper_tab_gravity.json configs/figures/paper_fig_fit.json \
  configs/figures/paper_shortcuts.json configs/figures/paper_fig_profile.json \
  --out data/studies/paper --cache data/studies/paper/cache --jobs 2 --adopt-revision 6d264abda1d5220e
rc=$?
echo "=== $(date -u +%FT%TZ) rc=$rc"
