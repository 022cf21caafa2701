#!/usr/bin/env bash
# Example 3: Theta(Omega) and an end-cap image for one's own material, as a figure set.
# Edit figures.json (the contact values are the material; docs/scenes.md lists every key,
# docs/figure-sets.md the figure kinds), then:
#
#   examples/my_material/run.sh [REPOSE] [OUT]      (defaults: build/repose, runs/my_material)
#
# The runs are cached by their resolved scene: run it again and nothing runs; change one value
# and only what it changes runs. Ctrl-C leaves checkpoints; the same command continues.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repose=${1:-build/repose}
out=${2:-runs/my_material}

# What would run, and what the cache holds already: nothing runs.
"$repose" figures "$here/figures.json" --out "$out" --dry-run

# The runs (as many at once as there are cores), the figures and the report.
"$repose" figures "$here/figures.json" --out "$out" --quiet

# Every number is in values.json; the report (report.html, report.md) draws them.
python3 - "$out/values.json" <<'PY'
import json, sys
values = json.load(open(sys.argv[1]))
for figure in values["figures"]:
    for series in figure["series"]:
        if series["role"] != "simulation":
            continue
        for x, y, e in zip(series["x"], series["y"], series["err"]):
            print(f"{figure['kind']}, {series['name']}: Omega = {x:g} rpm, Theta = {y:.2f} +- {e:.2f} deg")
    for fit in figure["fits"]:
        print(f"{figure['kind']}, {fit['name']}: " + ", ".join(f"{k} = {p['value']:.4g} +- {p['err']:.2g}" for k, p in fit["params"].items()))
PY
echo "report: $out/report.html"
