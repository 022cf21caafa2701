#!/usr/bin/env bash
# Smoke tier: every shipped scene config runs, shortened, through the real command and
# leaves a complete output directory; the bench prints its JSON contract.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

shopt -s nullglob
configs=("$root"/configs/examples/*.json)
[ ${#configs[@]} -gt 0 ] || fail "no shipped configs found"
for scene in "${configs[@]}"; do
  name=$(basename "$scene" .json)
  out="$work/$name"
  "$repose" run "$scene" --out "$out" --quiet \
     --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set phases.measure_rev=0.01 \
     --set output.snapshot_interval_s=0.01 \
     || fail "$name: repose run exited $?"
  [ -f "$out/result.json" ] || fail "$name: no result.json"
  [ -f "$out/snapshots.pvd" ] || fail "$name: no snapshots.pvd"
  n=$(ls "$out"/snapshots/*.vtp | wc -l)
  [ "$n" -ge 2 ] || fail "$name: expected at least 2 snapshots, found $n"
  python3 - "$out/result.json" <<'PY' || fail "$name: result.json contract"
import json, sys
r = json.load(open(sys.argv[1]))
for key in ("scene", "derived", "cost", "git_revision", "scene_hash", "observed", "outputs"):
    assert key in r, key
d = r["derived"]
for key in ("particles", "contact_time_s", "dt_s", "fill_level"):
    assert key in d, key
assert d["particles"] > 0
assert 0 < d["dt_s"] < d["contact_time_s"]["pair"]
assert r["outputs"]["snapshots"] >= 2
assert r["outputs"]["drum_geometry"] == "drum.vtp"  # the drum beside the snapshots, for ParaView
for phase in ("transient", "measure"):
    assert phase in r["cost"]["wall_seconds"], phase
assert r["scene"]["phases"]["measure_rev"] == 0.01
for key in ("theta_profile", "theta_endcap_deg", "theta_middle_deg", "fit", "regime", "surface_profile"):
    assert key in r, key
assert len(r["theta_profile"]["raw"]) == r["slices"] and len(r["theta_profile"]["smoothed"]) == r["slices"]
# The preset it ran with (the default), the keys the run overrode, and the built-in study's numbers.
p = r["preset"]
assert p["name"] == "balanced" and r["scene"]["preset"] == "balanced"
assert {o["key"] for o in p["overridden_by_scene"]} >= {"phases.measure_rev", "phases.transient_rev"}
assert p["measured"] is not None and p["measured"]["entry"] == "balanced", p.get("measured_note")
assert "theta_middle_deg" in p["measured"]["errors"]
assert r["model"]["axial_boundary"] in ("caps", "periodic", "mirror")
PY
  [ -f "$out/theta_profile.csv" ] || fail "$name: no theta_profile.csv"
  # The snapshots are self-describing VTK XML PolyData.
  head -c 400 "$out/snapshots/snapshot_00000.vtp" | grep -q 'type="PolyData"' || fail "$name: not a PolyData file"
  grep -q 'snapshot_00001.vtp' "$out/snapshots.pvd" || fail "$name: pvd does not index the snapshots"
  head -c 400 "$out/drum.vtp" | grep -q 'type="PolyData"' || fail "$name: no drum.vtp"
  # The same output directory with another scene is refused.
  if "$repose" run "$scene" --out "$out" --quiet --set seed=99 --set phases.measure_rev=0.001 2>"$work/err"; then
    fail "$name: a different scene overwrote the results without --force"
  fi
  grep -q "another scene" "$work/err" || fail "$name: refusal message: $(cat "$work/err")"
  echo "ok: $name"
done

# Same scene and seed: byte-identical snapshots.
first=$(basename "${configs[0]}" .json)
"$repose" run "${configs[0]}" --out "$work/again" --quiet \
   --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set phases.measure_rev=0.01 \
   --set output.snapshot_interval_s=0.01 || fail "rerun"
for f in "$work/$first"/snapshots/*.vtp; do
  cmp -s "$f" "$work/again/snapshots/$(basename "$f")" || fail "snapshot $(basename "$f") differs between identical runs"
done
# ... and the same result.json once the machine-dependent "cost" object is set aside.
python3 - "$work/$first/result.json" "$work/again/result.json" <<'PY' || fail "result.json differs between identical runs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for r in (a, b):
    for k in ("cost", "run_id", "checksum"): r.pop(k)  # the machine's, and the run's own id (its checksum covers it)
assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True), [k for k in a if a[k] != b.get(k)]
PY
echo "ok: identical runs give byte-identical snapshots and result.json (outside cost and the run's id)"

# Reusing the settled bed skips settling.
out="$work/reuse"
"$repose" run "${configs[0]}" --out "$out" --quiet --set fill.from_bed="\"$work/$(basename "${configs[0]}" .json)/settled_bed.vtp\"" \
   --set phases.transient_rev=0.002 --set phases.measure_rev=0.002 || fail "bed reuse run"
python3 -c "
import json,sys; r=json.load(open('$out/result.json'))
assert 'settle' not in r['cost']['wall_seconds'], r['cost']
assert r['derived']['particles'] > 0" || fail "bed reuse skipped no settling"
echo "ok: settled bed reuse"

# A periodic slab: no end caps, so no end-cap angle and no profile fit, and it says so.
"$repose" run "${configs[0]}" --out "$work/periodic" --quiet --set drum.axial_boundary=periodic \
   --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set phases.measure_rev=0.01 \
   --set output.snapshot_interval_s=0.01 --set 'output.renders=[]' || fail "periodic run"
python3 -c "
import json; r=json.load(open('$work/periodic/result.json'))
assert r['scene']['drum']['axial_boundary'] == 'periodic'
assert r['theta_endcap_deg'] is None and r['fit']['ok'] is False, r['fit']
assert r['theta_middle_deg']['value'] is not None
assert any('periodic' in w for w in r['warnings'])" || fail "periodic result"
echo "ok: periodic axis"
# Half a drum with a mirror cap: one end cap, the profile law over twice the length.
"$repose" run "${configs[0]}" --out "$work/mirror" --quiet --set drum.axial_boundary=mirror \
   --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set phases.measure_rev=0.01 \
   --set output.snapshot_interval_s=0.01 --set 'output.renders=[{"view": "profile", "width_px": 320, "height_px": 180}]' \
   || fail "mirror run"
python3 -c "
import json; r=json.load(open('$work/mirror/result.json'))
assert r['theta_endcap_deg']['cap_zL'] is None
assert abs(r['fit']['length_m'] - 2 * r['scene']['drum']['length_m']) < 1e-12, r['fit']
assert r['fit']['mirror'] is True" || fail "mirror result"
[ -f "$work/mirror/renders/profile.png" ] || fail "mirror profile image"
echo "ok: mirror axis"

# Offline measurement of a run directory and of one snapshot.
"$repose" measure "$work/$first" --out "$work/measured" || fail "measure run dir"
python3 -c "
import json; m=json.load(open('$work/measured/angles.json')); r=json.load(open('$work/$first/result.json'))
assert m['snapshots'] == r['outputs']['snapshots'], (m['snapshots'], r['outputs'])
# The same snapshots give the same angles offline as in-process.
a, b = m['theta_middle_deg']['value'], r['theta_middle_deg']['value']
assert (a is None and b is None) or abs(a - b) < 1e-9, (a, b)" || fail "offline measure differs from the in-process meter"
"$repose" measure "$work/$first/snapshots/snapshot_00000.vtp" > "$work/one.json" || fail "measure one snapshot"
python3 -c "import json; m=json.load(open('$work/one.json')); assert m['snapshots'] == 1" || fail "one-snapshot measure"
if "$repose" measure "$work/nowhere" 2>"$work/err"; then fail "measure accepted a missing path"; fi
grep -q "no such run directory" "$work/err" || fail "measure error: $(cat "$work/err")"
echo "ok: measure"

# The profile fit on a user's CSV.
python3 - "$work/profile.csv" <<'PY'
import math, sys
L, zeta = 0.2, 0.01
with open(sys.argv[1], "w") as f:
    f.write("z_m,theta_deg,err_deg\n")
    for k in range(40):
        z = (k + 0.5) * L / 40
        f.write(f"{z},{35 + 4 * (math.exp(-z / zeta) + math.exp(-(L - z) / zeta))},0.2\n")
PY
"$repose" fit "$work/profile.csv" --length-m 0.2 > "$work/fit.json" || fail "fit"
python3 -c "
import json; f=json.load(open('$work/fit.json'))
assert abs(f['zeta_m'] - 0.01) < 1e-4 and abs(f['theta_inf_deg'] - 35) < 0.01, f" || fail "fit values"
# Anchored: Theta_inf fixed at the truth, on the first 12 slices only (a short drum, no plateau).
head -13 "$work/profile.csv" > "$work/short.csv"
"$repose" fit "$work/short.csv" --length-m 0.2 --theta-inf-deg 35 --theta-inf-err-deg 0.05 > "$work/anchored.json" \
  || fail "anchored fit"
python3 -c "
import json; f=json.load(open('$work/anchored.json'))
assert f['anchored'] and f['ok'] and f['theta_inf_deg'] == 35, f
assert abs(f['zeta_m'] - 0.01) < 1e-4 and abs(f['delta_theta_deg'] - 4) < 0.01, f
lo, hi = f['zeta_chi2_plus_1_m']
assert lo < 0.01 < hi and f['zeta_err_m'] > 0, f" || fail "anchored fit values: $(cat "$work/anchored.json")"
if "$repose" fit "$work/profile.csv" --length-m 0.2 --theta-inf-err-deg 0.1 2>"$work/err"; then
  fail "fit took --theta-inf-err-deg without --theta-inf-deg"
fi
printf 'z_m,theta\n0.1,35\n' > "$work/bad.csv"
if "$repose" fit "$work/bad.csv" --length-m 0.2 2>"$work/err"; then fail "fit accepted a CSV without err_deg"; fi
grep -q "z_m, theta_deg, err_deg" "$work/err" || fail "fit error: $(cat "$work/err")"
echo "ok: fit"

# Theory: Theta0 = atan(0.51) at rest.
t=$("$repose" theory zik --omega-rpm 0 --radius-m 0.035)
python3 -c "import math; assert abs($t - math.degrees(math.atan(0.51))) < 1e-3" || fail "theory zik at rest: $t"
"$repose" theory zik --omega-rpm 20 --radius-m 0.035 --profile > "$work/zik.csv" || fail "theory profile"
head -1 "$work/zik.csv" | grep -q "x_m,y_m" || fail "theory profile header"
rc=0; "$repose" theory 2>"$work/theory.err" || rc=$?
[ $rc = 2 ] && grep -q "theory: give one of its commands (zik)" "$work/theory.err" || fail "repose theory alone: exit $rc, $(cat "$work/theory.err")"
echo "ok: theory"

# A scene that needs only the middle angle runs a periodic slab of 8 diameters, and says so.
"$repose" run "${configs[0]}" --out "$work/middle_only" --quiet --set 'analysis.needs=["theta_middle"]' \
   --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set phases.measure_rev=0.01 --set 'output.renders=[]' \
   || fail "middle-only run"
python3 - "$work/middle_only/result.json" <<'PY' || fail "middle-only run: model"
import json, sys
r = json.load(open(sys.argv[1]))
m = r["model"]
assert m["axial_boundary"] == "periodic" and "only for theta_middle" in m["chosen_by"], m
assert abs(m["length_m"] - 8 * r["scene"]["grains"]["diameter_m"]) < 1e-12 and m["stands_for_length_m"] > m["length_m"], m
assert r["theta_endcap_deg"] is None and r["theta_middle_deg"]["value"] is not None
assert r["preset"]["measured"]["entry"] == "balanced_slab", r["preset"]
PY
"$repose" presets > "$work/presets.txt" || fail "repose presets"
grep -q "^balanced (default)" "$work/presets.txt" || fail "repose presets: no default"
"$repose" presets --json | python3 -c "import json,sys; d=json.load(sys.stdin); assert [p['name'] for p in d['presets']] == ['fast', 'balanced', 'accurate']" \
   || fail "repose presets --json"
echo "ok: presets and the automatic boundary"

# A window of a longer run's snapshots measures what a shorter run measures: the same
# trajectory, snapshot for snapshot (repose measure --window-rev).
win=(--quiet --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set output.snapshot_interval_s=0.01 --set 'output.renders=[]')
"$repose" run "${configs[0]}" --out "$work/win_long" "${win[@]}" --set phases.measure_rev=0.04 || fail "window: long run"
"$repose" run "${configs[0]}" --out "$work/win_short" "${win[@]}" --set phases.measure_rev=0.02 || fail "window: short run"
"$repose" measure "$work/win_long" --window-rev 0.02 > "$work/win_long.json" || fail "measure --window-rev"
"$repose" measure "$work/win_short" > "$work/win_short.json" || fail "measure (short run)"
"$repose" measure "$work/win_long" --skip-rev 0.01 --window-rev 0.02 > "$work/win_skip.json" || fail "measure --skip-rev"
python3 - "$work/win_long.json" "$work/win_short.json" "$work/win_short/result.json" "$work/win_skip.json" <<'PY' || fail "window equals the shorter run"
import json, sys
w, s, run, k = (json.load(open(p)) for p in sys.argv[1:5])
assert w["window"]["snapshots"] == s["window"]["snapshots"] < w["window"]["of_snapshots"], (w["window"], s["window"])
for key in ("theta_middle_deg", "theta_endcap_deg", "fit", "theta_profile"):
    assert w[key] == s[key], key
assert w["observed"]["steps"] == s["observed"]["steps"] and w["derived"] == s["derived"]
# The short run's own result measured the same snapshots in flight.
assert abs(s["theta_middle_deg"]["value"] - run["theta_middle_deg"]["value"]) < 1e-9, (s["theta_middle_deg"], run["theta_middle_deg"])
assert k["window"]["snapshots"] == w["window"]["snapshots"] and k["window"]["first_time_s"] > w["window"]["first_time_s"]
assert k["observed"]["steps"] > w["observed"]["steps"]
PY
expect_fail() {  # message, command...: exits non-zero and says message
  local msg=$1; shift
  if "$@" > "$work/out" 2> "$work/err"; then fail "$* succeeded"; fi
  grep -q -- "$msg" "$work/err" || { cat "$work/err"; fail "$*: no '$msg'"; }
}
expect_fail "does not fit the snapshots" "$repose" measure "$work/win_short" --window-rev 0.5
echo "ok: measure windows"

# Without a terminal a run prints plain progress lines (a log of a long run shows how far it is).
# The engine reports at most every 0.5 s of wall time: the measure phase must last longer than
# that (0.01 revolutions took 0.5 s once the force loop was vectorised, and printed none).
"$repose" run "${configs[0]}" --out "$work/progress" --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 \
   --set phases.measure_rev=0.05 --set 'output.renders=[]' --progress-every-minutes 0.0001 2> "$work/progress.err" || fail "progress run"
grep -q '^repose: \[measure\] .* s simulated (.* %), .* steps/s, phase ETA ' "$work/progress.err" || { cat "$work/progress.err"; fail "no progress line"; }
if grep -q $'\033' "$work/progress.err"; then fail "terminal escapes in a log"; fi
echo "ok: progress lines"

# The bench's JSON contract (tiny drum; the bed is settled once into a private cache).
"$repose" bench --grains 1000 --steps 50 --json --cache "$work/cache" > "$work/bench.json" || fail "bench"
python3 - "$work/bench.json" <<'PY' || fail "bench JSON"
import json, sys
r = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
for key in ("particles", "steps", "threads", "particle_steps_per_second", "bytes_per_grain"):
    assert key in r, key
assert r["steps"] == 50 and r["threads"] == 1 and r["particle_steps_per_second"] > 0
PY
# A tiled bed: copies of one settled 2.5 cm periodic slab, cut at the caps (about 3,500 grains a
# copy, a tenth of them lost at the two cuts), so 4 copies' length holds about 4 copies' grains.
"$repose" bench --tiled-bed --grains 14000 --steps 20 --json --cache "$work/cache" > "$work/tiled.json" || fail "bench --tiled-bed"
python3 - "$work/tiled.json" <<'PY' || fail "bench --tiled-bed JSON"
import json, sys
r = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
assert r["bed"] == "settled periodic slab, tiled", r["bed"]
assert 0.8 * 14000 < r["particles"] <= 14000, r["particles"]
assert r["particle_steps_per_second"] > 0
# A settled bed has about 6 contacts a grain, so a half list about 3 pairs a grain plus the
# near misses within the skin (3.85-3.99 from 3,200 to 300,000 grains).
assert 3 < r["list_pairs_per_grain"] < 5, r["list_pairs_per_grain"]
PY
# The diagnostics: mirrored copies of the bed stepped in turn (the cost is per grain of all
# copies), caches evicted before each step, untimed warm-up steps; a copy count other than 1,
# 2 or 4 is refused with the option's name.
"$repose" bench --tiled-bed --grains 3500 --steps 10 --warm-steps 5 --mirrored-copies 2 --evict-caches --json \
  --cache "$work/cache" > "$work/diag.json" || fail "bench diagnostics"
python3 - "$work/diag.json" <<'PY' || fail "bench diagnostics JSON"
import json, sys
r = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
assert r["mirrored_copies"] == 2 and r["evicted_caches"] is True and r["warm_steps"] == 5, r
assert r["steps"] == 10 and r["particle_steps_per_second"] > 0
# Two copies of the bed: the memory per grain stays a grain's, not two.
assert r["bytes_per_grain"] < 400, r["bytes_per_grain"]
assert abs(r["ns_per_particle_step"] * 1e-9 * r["particle_steps_per_second"] - 1) < 1e-9
PY
if "$repose" bench --grains 1000 --steps 5 --mirrored-copies 3 --cache "$work/cache" 2> "$work/copies.err"; then
  fail "bench --mirrored-copies 3 was accepted"
fi
grep -q -- "--mirrored-copies" "$work/copies.err" || { cat "$work/copies.err"; fail "the refusal does not name --mirrored-copies"; }
# Two threads wait at the step's barriers by a short spin, then a sleep (app/main.cpp); a
# policy the user sets is kept as it is, and the JSON records what ran.
wait_of() { python3 -c 'import json,sys; print(json.loads(sys.stdin.read().strip().splitlines()[-1])["omp_wait_policy"])'; }
w=$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$repose" bench --grains 1000 --steps 5 --threads 2 --json --cache "$work/cache" | wait_of)
[ "$w" = "passive, GOMP_SPINCOUNT=2000" ] || fail "two threads' default waiting: $w"
w=$(env -u OMP_WAIT_POLICY GOMP_SPINCOUNT=100 "$repose" bench --grains 1000 --steps 5 --threads 2 --json --cache "$work/cache" | wait_of)
[ "$w" = "passive, GOMP_SPINCOUNT=100" ] || fail "the user's GOMP_SPINCOUNT was not kept: $w"
w=$(env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=active "$repose" bench --grains 1000 --steps 5 --threads 2 --json --cache "$work/cache" | wait_of)
[ "$w" = "active" ] || fail "the user's OMP_WAIT_POLICY was not kept: $w"
echo "ok: bench"

# Every shipped figure set plans (each point's scene, contact constants and fill are checked,
# nothing runs); quick.json, the main job, runs end to end with its phases shortened.
for set in "$root"/configs/figures/*.json; do
  name=$(basename "$set" .json)
  "$repose" figures "$set" --out "$work/fs-$name" --dry-run > "$work/dry-$name.txt" || fail "figure set $name: --dry-run exited $?"
  grep -q "points" "$work/dry-$name.txt" || fail "figure set $name: no plan printed"
done
# Every shipped calibration plans its first batch (nothing runs).
for cal in "$root"/configs/calibration/*.json; do
  name=$(basename "$cal" .json)
  "$repose" calibrate "$cal" --out "$work/cal-$name" --cache "$work/cal-cache-$name" --dry-run > "$work/dry-cal-$name.txt" 2>&1 \
    || fail "calibration $name: --dry-run exited $?: $(tail -3 "$work/dry-cal-$name.txt")"
  grep -q "core-hours per evaluation" "$work/dry-cal-$name.txt" || fail "calibration $name: no cost estimate printed"
done
# Its accuracy-driven sweep keeps its rules, between a shortened floor and ceiling.
python3 - "$root/configs/figures/quick.json" "$work/quick_short.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.pop("$schema", None)
for sweep in d["sweeps"]:
    s = sweep["set"]
    if s.get("phases.length") == "accuracy":
        s.update({"phases.transient_rev": 0.01, "phases.transient_max_rev": 0.02,
                  "phases.measure_rev": 0.03, "phases.measure_max_rev": 0.05})
json.dump(d, open(sys.argv[2], "w"))
PY
"$repose" figures "$work/quick_short.json" --out "$work/quick" --quiet \
   --set phases.settle_max_s=0.05 --set phases.transient_rev=0.01 --set phases.measure_rev=0.03 \
   --set output.snapshot_interval_s=0.01 || fail "quick.json (shortened) exited $?"
for f in report.html report.md values.json figures/theta_omega.png figures/theta_d.png figures/zeta_r_vs_d_r.png; do
  [ -s "$work/quick/$f" ] || fail "quick.json: missing $f"
done
echo "ok: figure sets"
echo "1 passed, 0 failed"
