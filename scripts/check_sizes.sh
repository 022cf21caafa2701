#!/usr/bin/env bash
# What git keeps stays small: no tracked file over 1 MiB (beds, checkpoints, snapshots and logs
# are rebuilt, not committed), and the kept studies (data/studies/) under 15 MB in all.
# Run by scripts/test.sh, so CI refuses a commit that adds either.
set -euo pipefail
cd "$(dirname "$0")/.."
limit_file=$((1024 * 1024))
limit_studies=15000000
big=$(git ls-files -z | xargs -0 -r stat -c '%s %n' 2>/dev/null | awk -v l=$limit_file '$1 > l {printf "  %s (%.2f MiB)\n", $2, $1 / 1048576}')
if [ -n "$big" ]; then
  echo "sizes: tracked files over 1 MiB (keep them out of git; see data/studies/README.md):"
  echo "$big"
  exit 1
fi
studies=$(git ls-files -z data/studies | xargs -0 -r stat -c '%s' | awk '{s += $1} END {print s + 0}')
if [ "$studies" -gt $limit_studies ]; then
  echo "sizes: data/studies/ holds $studies bytes in git, over $limit_studies (what a study keeps: data/studies/README.md)"
  exit 1
fi
echo "sizes: no tracked file over 1 MiB; data/studies/ $(awk -v s="$studies" 'BEGIN {printf "%.1f", s / 1e6}') MB of 15"
