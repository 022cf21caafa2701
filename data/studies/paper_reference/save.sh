#!/usr/bin/env bash
# Saves the paper-scale study's state into git's reach, for the next session's
# continue.sh: every file of the reference run, of the tradeoff set's cache (finished
# results, settled beds, the running point's checkpoint) and the two logs, each as
# state/<path under runs/>.xz.NN, the xz stream cut into 1 MiB parts (the repository keeps
# no file over 2 MiB). A file that has not changed keeps its old parts byte for byte (xz is
# deterministic), so git stores only what moved: in practice the two checkpoints.
# Files runs/ no longer has (the checkpoint of a run that has finished) are dropped.
# Checkpoints are renamed into place whole, so saving while the runs go on is safe. Run
# from anywhere in the checkout, then commit data/studies/paper_reference/state:
#   data/studies/paper_reference/save.sh
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
state=data/studies/paper_reference/state
mkdir -p "$state"
keep=$(mktemp) parts=$(mktemp -d)
trap 'rm -rf "$keep" "$parts"' EXIT
while IFS= read -r f; do
  mkdir -p "$(dirname "$state/$f")"
  rm -f "$parts"/*
  xz -6 -T1 -c "runs/$f" | split -b 1M -d -a 2 - "$parts/"
  changed=0
  for p in "$parts"/*; do
    out="$state/$f.xz.$(basename "$p")"
    echo "$f.xz.$(basename "$p")" >> "$keep"
    cmp -s "$p" "$out" 2>/dev/null || { mv "$p" "$out"; changed=1; }
  done
  [ $changed = 0 ] || echo "saved runs/$f"
done < <(cd runs && find paper_reference tradeoff/cache paper_reference.log tradeoff.log -type f \
           ! -name .lock ! -name '*.tmp.*' ! -name '*.part' 2>/dev/null | sort)
while IFS= read -r f; do
  grep -qxF "$f" "$keep" || { rm "$state/$f"; echo "dropped $f (no longer in runs/)"; }
done < <(cd "$state" && find . -type f -printf '%P\n')
find "$state" -type d -empty -delete
du -sh "$state"
