#!/bin/bash
# Side session beside campaign7 (same cache, the runner's locks keep each run to one session):
# the cheap fast-preset middle slabs of fig. angle, the gravity table and fig. fit first, so
# that Theta_inf and Theta(d), Theta(g), Theta(Omega) middles are measured this session.
# fig. profile is in the call only for the adoption check (its kept verification).
cd /work/main
BIN=runs/bin/repose-7101a62
echo "=== $(date -u +%FT%TZ) start"
nice -n 10 $BIN figures runs/side/side_angle_middle.json runs/side/side_gravity_middle.json runs/side/side_fit_middle.json \
  configs/figures/paper_fig_profile.json \
  --out runs/side/out --cache data/studies/paper/cache --jobs 1 --adopt-revision 6d264abda1d5220e
echo "=== $(date -u +%FT%TZ) rc=$?"
