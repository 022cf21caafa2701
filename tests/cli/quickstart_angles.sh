#!/usr/bin/env bash
# A short real drum run (the bundled quickstart at the fast preset's settings: t_c/10, half a
# revolution of transient, one measured): the angle meter must give angles in the physical
# range, the end caps higher than the middle, with error bars. The fast settings cost 0.375x
# the scene's own (t_c/20, 1 + 1 revolutions), with the same measured revolution; the preset
# study measured their bias at -0.38 +- 0.35 deg at the end caps and -0.09 +- 0.23 in the middle.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$repose" run "$root/configs/examples/quickstart.json" --out "$work/run" --quiet \
  --set time.steps_per_contact=10 --set phases.transient_rev=0.5 --set phases.measure_rev=1
python3 - "$work/run/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
cap, mid = r["theta_endcap_deg"], r["theta_middle_deg"]
print(f"end caps {cap['value']:.2f} +- {cap['err']:.2f}, middle {mid['value']:.2f} +- {mid['err']:.2f}, regime {r['regime']}")
assert 25 < mid["value"] < 50 and 25 < cap["value"] < 50, (cap, mid)
assert cap["err"] > 0 and mid["err"] > 0
# End caps higher than the middle (the paper's boundary effect).
assert cap["value"] > mid["value"], (cap, mid)
assert all(p["err_deg"] is not None and p["err_deg"] > 0 for p in r["theta_profile"]["raw"])
PY
echo "1 passed, 0 failed"
