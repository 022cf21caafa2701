#!/bin/bash
# Session 7 side process: fig. range's cheap points at R = 7 and 10.5 cm (d >= 6 and 9 mm) and
# R = 3.5 cm's 4.5 mm, with their slabs (the same scenes as paper_fig_range.json, the same keys),
# so that its piecewise fit holds more than one radius this session.
cd /work/main
BIN=runs/bin/repose-6c260d3
echo "=== $(date -u +%FT%TZ) start"
nice -n 5 $BIN figures runs/side7/side_range_large_d.json configs/figures/paper_fig_profile.json \
  --out runs/side7/out --cache data/studies/paper/cache --jobs 1 --adopt-revision 6d264abda1d5220e
echo "=== $(date -u +%FT%TZ) rc=$?"
