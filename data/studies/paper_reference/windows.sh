#!/usr/bin/env bash
# The reference run's windows: what a shorter averaging window, a longer transient or another
# slice width measures on the same trajectory, from the run's own snapshots (no new run).
# They are kept results of configs/figures/tradeoff.json.
#   data/studies/paper_reference/windows.sh RUN_DIR [REPOSE]
set -euo pipefail
run=${1:?usage: windows.sh RUN_DIR [REPOSE]}
repose=${2:-./build/repose}
out="$(cd "$(dirname "$0")" && pwd)/windows"
mkdir -p "$out"
window() {  # name, repose measure options: written whole or not at all
  local name=$1; shift
  "$repose" measure "$run" "$@" > "$out/$name.json.part" || { rm -f "$out/$name.json.part"; exit 1; }
  mv "$out/$name.json.part" "$out/$name.json"
  echo "wrote $out/$name.json"
}
window measure_1rev --window-rev 1
window measure_2rev --window-rev 2
window measure_4rev --window-rev 4
window transient_2rev_measure_4rev --skip-rev 1 --window-rev 4
window transient_3rev_measure_3rev --skip-rev 2 --window-rev 3
window slice_2.5mm --slice-width-m 0.0025
window slice_10mm --slice-width-m 0.01
