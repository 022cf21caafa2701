#!/usr/bin/env bash
# Closes the paper-scale study once both jobs of continue.sh are done: keeps the reference
# run's result (result.json, theta_profile.csv and its windows/) here, draws
# configs/figures/tradeoff.json's report from the set's cached runs with this checkout's
# build (--results-revision: runs nothing, judges the runs of the study's build against the
# kept reference) and keeps that report in data/studies/tradeoff/. What is left by hand is
# said at the end. Run from anywhere in the checkout:
#   data/studies/paper_reference/finish.sh
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
here=data/studies/paper_reference
source "$here/study.sh"

[ -f runs/paper_reference/result.json ] || {
  echo "finish.sh: runs/paper_reference/result.json is not there: the reference run has not finished" >&2
  exit 1
}
if set_left; then
  echo "finish.sh: the tradeoff set has the points above left (continue.sh goes on with them)" >&2
  exit 1
fi

rm -rf "$here/windows"
cp runs/paper_reference/result.json runs/paper_reference/theta_profile.csv "$here/"
cp -r runs/paper_reference/windows "$here/windows"
echo "kept the reference's result.json, theta_profile.csv and windows/ in $here"

# The report is drawn by this checkout's code (an up-to-date build is quick to check).
[ -f build/CMakeCache.txt ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target repose > /dev/null
rm -rf runs/tradeoff/report
./build/repose figures configs/figures/tradeoff.json --out runs/tradeoff/report --cache runs/tradeoff/cache \
  --results-revision "$results_revision"
rm -rf data/studies/tradeoff
mkdir -p data/studies/tradeoff
cp -r runs/tradeoff/report/{report.md,report.html,values.json,figures} data/studies/tradeoff/
echo "kept the report in data/studies/tradeoff/"
cat <<EOF
Left by hand:
- read data/studies/tradeoff/report.md; write its table and reading into README's speed-against-
  accuracy section, and choose the defaults from its Pareto front (say which, and why);
- say there that the set's wall seconds are lower bounds (see $here/README.md): its costs
  compare in particle-steps;
- git rm -r $here/state (the runs' saved state is no longer needed) and say so in $here/README.md;
- commit $here/{result.json,theta_profile.csv,windows} and data/studies/tradeoff/.
EOF
