#!/usr/bin/env bash
# Saves the paper-scale study's state into git's reach, for the next session's
# continue.sh: every file of the reference run, of the tradeoff set's cache (finished
# results, settled beds, the running point's checkpoint) and the two logs, each as
# state/<path under runs/>.xz. A file that has not changed keeps its old .xz byte for byte
# (xz is deterministic), so git stores only what moved: in practice the two checkpoints.
# Files runs/ no longer has (the checkpoint of a run that has finished) are dropped.
# Checkpoints are renamed into place whole, so saving while the runs go on is safe. Run
# from anywhere in the checkout, then commit data/studies/paper_reference/state:
#   data/studies/paper_reference/save.sh
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
state=data/studies/paper_reference/state
mkdir -p "$state"
keep=$(mktemp)
trap 'rm -f "$keep"' EXIT
while IFS= read -r f; do
  out="$state/$f.xz"
  echo "$f.xz" >> "$keep"
  mkdir -p "$(dirname "$out")"
  xz -6 -T1 -c "runs/$f" > "$out.part"
  if [ -f "$out" ] && cmp -s "$out" "$out.part"; then rm "$out.part"; else mv "$out.part" "$out"; echo "saved runs/$f"; fi
done < <(cd runs && find paper_reference tradeoff/cache paper_reference.log tradeoff.log -type f \
           ! -name .lock ! -name '*.tmp.*' ! -name '*.part' 2>/dev/null | sort)
while IFS= read -r f; do
  grep -qxF "$f" "$keep" || { rm "$state/$f"; echo "dropped $f (no longer in runs/)"; }
done < <(cd "$state" && find . -type f -name '*.xz' -printf '%P\n')
find "$state" -type d -empty -delete
du -sh "$state"
