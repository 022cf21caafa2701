#!/bin/bash
# Side process B, session 8: the wall slip check with the friction scan (2.5 and 4 mm, both wall frictions, caps and slabs, preset fast) with d57f094, its own cache (a new results revision).
cd /work/main
BIN=runs/bin/repose-d57f094
echo "=== $(date -u +%FT%TZ) start"
nice -n 5 $BIN figures data/studies/paper_wall_slip/paper_wall_slip.json --out data/studies/paper_wall_slip --cache data/studies/paper_wall_slip/cache --jobs 1
echo "=== $(date -u +%FT%TZ) rc=$?"
