#!/usr/bin/env bash
# Puts back under runs/ what save.sh saved at the last stop, for continue.sh: each
# state/<path>.xz.NN (its parts in order) becomes runs/<path> when runs/ lacks that file (a
# newer local state wins).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
state=data/studies/paper_reference/state
[ -d "$state" ] || exit 0
while IFS= read -r f; do
  base=${f%.xz.00}
  dest="runs/$base"
  [ -e "$dest" ] && continue
  mkdir -p "$(dirname "$dest")"
  cat "$state/$base".xz.[0-9][0-9] | xz -dc > "$dest.part" && mv "$dest.part" "$dest"
  echo "restored $dest"
done < <(cd "$state" && find . -type f -name '*.xz.00' -printf '%P\n' | sort)
