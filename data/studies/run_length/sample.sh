#!/bin/bash
# Runs sample.py's scenes (two at a time), then its summary. Usage: sample.sh [REPOSE]
set -u
here=$(cd "$(dirname "$0")" && pwd)
repose=${1:-$here/../../../build/repose}
python3 "$here/sample.py" scenes
mkdir -p "$here/sample/runs"
ls "$here"/sample/scenes/*.json | xargs -P 2 -I{} bash -c '
  key=$(basename {} .json); dir="'"$here"'/sample/runs/$key"
  [ -f "$dir/result.json" ] || "'"$repose"'" run {} --out "$dir" --force --threads 1 > "$dir.log" 2>&1 || echo "run $key failed"'
python3 "$here/sample.py" summary
