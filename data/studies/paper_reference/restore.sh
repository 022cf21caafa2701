#!/usr/bin/env bash
# Puts back under runs/ what save.sh saved at the last stop, for continue.sh: each
# state/<path>.xz becomes runs/<path> when runs/ lacks that file (a newer local state wins).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
state=data/studies/paper_reference/state
[ -d "$state" ] || exit 0
while IFS= read -r f; do
  dest="runs/${f%.xz}"
  [ -e "$dest" ] && continue
  mkdir -p "$(dirname "$dest")"
  xz -dc "$state/$f" > "$dest.part" && mv "$dest.part" "$dest"
  echo "restored $dest"
done < <(cd "$state" && find . -type f -name '*.xz' -printf '%P\n' | sort)
