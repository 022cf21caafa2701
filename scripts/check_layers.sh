#!/usr/bin/env bash
# The layers of ARCHITECTURE.md, as the includes run: a folder includes only folders below it
# (and itself). Fails naming each include that reaches up or sideways. Run by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 - <<'PY'
import re, subprocess, sys
# Lowest first; folders on one line may not include each other except as listed.
layers = [["engine"], ["analysis"], ["io"], ["render"], ["scene"], ["results"], ["run"], ["study"],
          ["figures"], ["report", "bench"], ["calibration"], ["app"]]
rank = {folder: k for k, level in enumerate(layers) for folder in level}
bad = []
for f in subprocess.check_output(["git", "ls-files", "*.cpp", "*.hpp"], text=True).split():
    top = f.split("/")[0]
    if top not in rank:
        continue
    for n, line in enumerate(open(f, encoding="utf-8"), 1):
        m = re.match(r'\s*#include "([a-z_]+)/', line)
        if m and m.group(1) in rank and m.group(1) != top and rank[m.group(1)] >= rank[top]:
            bad.append(f"  {f}:{n}: {top}/ includes {m.group(1)}/ ({line.strip()})")
if bad:
    print("layers: includes that reach up or sideways (ARCHITECTURE.md, 'Layers'):")
    print("\n".join(bad))
    sys.exit(1)
print("layers: " + " < ".join("/".join(level) for level in layers) + ": every include reaches down")
PY
