#!/usr/bin/env bash
# `repose calibrate` end to end on a tiny periodic slab (810 grains, ~8 s a run): a target
# made by repose itself at friction_pp = 0.18 (one speed, read from a CSV through a column
# mapping) is calibrated back from a start at 0.14; the session is stopped by SIGTERM after
# its first finished runs and resumed without re-running any of them; a finished
# calibration reruns from the cache alone; the calibrated scene plans as it is; bad
# calibration files are refused before anything runs.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'pkill -f "$work" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
scene=$(cd "$root" && pwd)/tests/calibration/tiny_scene.json
truth=0.18

# ---- The target: repose's own measurement at the known value.
"$repose" run "$scene" --out "$work/truth" --set contact.friction_pp=$truth --set drum.omega_rpm=40 -q
python3 - "$work/truth/result.json" "$work/targets.csv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
t = r["theta_middle_deg"]
with open(sys.argv[2], "w") as f:
    f.write("# made by repose at friction_pp = 0.18\nseries,omega_rpm,theta_deg,theta_err\n")
    f.write(f"repose,40,{t['value']},{t['err']}\n")
    f.write("other,40,10,0.1\n")      # filtered out by "rows"
    f.write("repose,400,10,0.1\n")    # filtered out by "range"
PY
cat > "$work/cal.json" <<EOF
{
  "name": "tiny",
  "base_scene": "$scene",
  "parameters": [{"key": "contact.friction_pp", "min": 0.05, "max": 0.3, "start": 0.14}],
  "targets": [{"csv": "targets.csv", "quantity": "theta_middle_deg",
               "columns": {"drum.omega_rpm": "omega_rpm", "value": "theta_deg", "error": "theta_err"},
               "rows": {"series": "repose"}, "range": {"omega_rpm": [1, 100]}}],
  "budget": {"evaluations": 14}
}
EOF

# ---- Dry run: the screen's plan, nothing run.
"$repose" calibrate "$work/cal.json" --out "$work/out" --dry-run >"$work/dry.txt" 2>&1 || fail "dry run exited $?: $(cat "$work/dry.txt")"
grep -q "next: screen of 3 evaluation" "$work/dry.txt" || fail "dry run: no screen plan: $(cat "$work/dry.txt")"
grep -q "core-hours per evaluation" "$work/dry.txt" || fail "dry run: no cost estimate"
[ ! -e "$work/out/cache" ] || fail "the dry run ran something"

# ---- A session stopped by SIGTERM once two runs have finished, then resumed.
"$repose" calibrate "$work/cal.json" --out "$work/out" --jobs 2 >"$work/s1.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ "$(grep -c "done in" "$work/s1.log" || true)" -ge 2 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.2
done
kill -TERM $pid 2>/dev/null || true
rc=0; wait $pid || rc=$?
[ $rc -eq 143 ] || fail "the stopped session exited $rc, expected 143: $(tail -5 "$work/s1.log")"
[ ! -e "$work/out/calibration.json" ] || fail "a stopped session left calibration.json"
grep -q "continue with the same command" "$work/s1.log" || fail "the stopped session did not say how to continue"
grep -o "done in [0-9]* s: .*" "$work/s1.log" | sed 's/^done in [0-9]* s: //' >"$work/finished.txt" || true
[ -s "$work/finished.txt" ] || fail "no run finished before SIGTERM"

"$repose" calibrate "$work/cal.json" --out "$work/out" --jobs 2 >"$work/s2.log" 2>&1 || fail "the resumed session exited $?: $(tail -5 "$work/s2.log")"
while IFS= read -r label; do
  if grep -qF "started $label" "$work/s2.log"; then fail "the resumed session ran '$label' again"; fi
done <"$work/finished.txt"
grep -q "runs done before this session (cache)" "$work/s2.log" || fail "the resumed session did not use the cache"

python3 - "$work/out/calibration.json" $truth <<'PY' || fail "calibration.json contract"
import json, sys
v = json.load(open(sys.argv[1])); truth = float(sys.argv[2])
assert v["status"] == "converged", v["status"]
p = v["parameters"][0]
assert p["key"] == "contact.friction_pp" and p["identified"], p
# Within 2 sigma: a single seeded case lies inside 1 sigma only 68 % of the time (the
# unit tier checks the coverage itself on a stand-in model).
assert abs(p["value"] - truth) <= 2 * p["err"], (p["value"], p["err"])
assert 0 < p["err"] < 0.05, p
assert v["evaluations"][0]["stage"] == "screen" and v["evaluations"][-1]["stage"] == "verify"
assert len(v["targets"]) == 1 and v["targets"][0]["at"] == {"drum.omega_rpm": 40.0}, v["targets"]
assert "measured_at_calibration" in v["targets"][0]
assert v["screen"][0]["moves_a_target"]
assert v["cost"]["core_hours_measured"] > 0
assert all(m == "periodic slab" for e in v["evaluations"] for m in e["models"]), "theta_middle runs on the slab"
print("calibrated friction_pp = %.4f +- %.4f (truth %.2f), %d evaluations" % (p["value"], p["err"], truth, len(v["evaluations"])))
PY
for f in report.html report.md calibrated_scene.json calibrated_material.json figures/sensitivity.png figures/objective.png figures/targets.png figures/targets.svg; do
  [ -s "$work/out/$f" ] || fail "missing $f"
done
grep -q "Not identified\|identified" "$work/out/report.md" || fail "report.md lacks the identifiability"
# The calibrated scene plans as it is.
cat > "$work/check_set.json" <<EOF
{"name": "check", "base_scene": "$work/out/calibrated_scene.json", "sweeps": [{"name": "s", "vary": {"drum.omega_rpm": [40]}}],
 "figures": [{"kind": "theta_omega"}]}
EOF
"$repose" figures "$work/check_set.json" --out "$work/check" --dry-run >/dev/null 2>&1 || fail "calibrated_scene.json does not plan"
python3 -c "
import json,sys; s=json.load(open('$work/out/calibrated_scene.json')); v=json.load(open('$work/out/calibration.json'))
assert abs(s['contact']['friction_pp'] - v['parameters'][0]['value']) < 1e-12
m=json.load(open('$work/out/calibrated_material.json'))
assert m['name'] == 'tiny_calibrated' and abs(m['contact']['friction_pp'] - v['parameters'][0]['value']) < 1e-12, m" || fail "calibrated_scene.json or calibrated_material.json does not hold the calibrated value"

# ---- A finished calibration reruns from the cache alone, to the same numbers.
cp "$work/out/calibration.json" "$work/first.json"
"$repose" calibrate "$work/cal.json" --out "$work/out" >"$work/s3.log" 2>&1 || fail "the cached rerun exited $?"
if grep -q "started" "$work/s3.log"; then fail "the cached rerun ran something: $(grep started "$work/s3.log" | head -3)"; fi
python3 - "$work/first.json" "$work/out/calibration.json" <<'PY' || fail "the cached rerun gave other numbers"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for v in (a, b): v.pop("cost")
for e in a["evaluations"] + b["evaluations"]: e.pop("status", None)
assert a == b
PY
"$repose" calibrate "$work/cal.json" --out "$work/out" --dry-run 2>/dev/null | grep -q "the search has ended" || fail "dry run of a finished calibration"

# ---- --adopt-revision: the cache is read under the revision named, not this build's. Its
# own revision replays everything (and the report says nothing was adopted); another
# finds none of these runs; a malformed one is refused.
own=$(python3 -c "import json; print(json.load(open('$work/first.json'))['results_revision'])")
"$repose" calibrate "$work/cal.json" --out "$work/out" --adopt-revision "$own" --dry-run 2>/dev/null | grep -q "the search has ended" || fail "--adopt-revision of this build's own revision does not replay the cache"
"$repose" calibrate "$work/cal.json" --out "$work/out" --adopt-revision 0123456789abcdef --dry-run >"$work/adopt.txt" 2>&1 || fail "--adopt-revision dry run exited $?"
grep -q "keyed under results revision 0123456789abcdef" "$work/adopt.txt" || fail "--adopt-revision does not say which revision keys the runs: $(cat "$work/adopt.txt")"
grep -q "^next: screen" "$work/adopt.txt" || fail "--adopt-revision of another revision still found this build's runs: $(cat "$work/adopt.txt")"
# A real session never adds runs under another revision before a re-run of one of them
# matches bit for bit: with none of that revision's runs in the cache, it refuses at once.
rc=0; "$repose" calibrate "$work/cal.json" --out "$work/adopt_out" --adopt-revision 0123456789abcdef >"$work/adopt_run.txt" 2>&1 || rc=$?
[ $rc -eq 1 ] || fail "--adopt-revision of a revision with no runs: exit $rc, expected 1: $(tail -3 "$work/adopt_run.txt")"
grep -q "nothing to verify this build" "$work/adopt_run.txt" || fail "--adopt-revision refusal does not say why: $(tail -3 "$work/adopt_run.txt")"
if grep -q "started" "$work/adopt_run.txt"; then fail "--adopt-revision ran before verifying"; fi
rc=0; "$repose" calibrate "$work/cal.json" --out "$work/out" --adopt-revision 12345 --dry-run >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "--adopt-revision 12345: exit $rc, expected 2"

# ---- Two MPI ranks replay the same calibration from the same cache, to the same numbers
# (every batch's outcomes are gathered and handed to both ranks, which must agree).
command -v mpirun >/dev/null || fail "mpirun not found (scripts/setup.sh installs OpenMPI)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpirun -np 2 "$repose" calibrate "$work/cal.json" --out "$work/mpi" --cache "$work/out/cache" >"$work/mpi.log" 2>&1 || fail "mpirun -np 2 exited $?: $(tail -5 "$work/mpi.log")"
python3 - "$work/first.json" "$work/mpi/calibration.json" <<'PY' || fail "2 ranks gave other numbers"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for v in (a, b): v.pop("cost")
for e in a["evaluations"] + b["evaluations"]: e.pop("status", None)
assert a == b
PY

# ---- Bad calibration files: exit 2, a message naming the key, nothing run.
bad() {  # $1 = name, $2 = Python statements on the document d, $3 = text the message must hold
  python3 - "$work/cal.json" "$work/bad_$1.json" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(d, open(sys.argv[2], "w"))
PY
  local rc=0
  "$repose" calibrate "$work/bad_$1.json" --out "$work/bad_$1" >"$work/bad_$1.txt" 2>&1 || rc=$?
  [ $rc -eq 2 ] || fail "bad $1: exit $rc, expected 2: $(cat "$work/bad_$1.txt")"
  grep -qF -- "$3" "$work/bad_$1.txt" || fail "bad $1: message lacks '$3': $(cat "$work/bad_$1.txt")"
  [ ! -e "$work/bad_$1/cache" ] || fail "bad $1: something ran"
}
bad unknown_key 'd["parameters"][0]["key"] = "contact.frition_pp"' 'frition_pp'
bad bound 'd["parameters"] = [{"key": "contact.restitution_pp", "min": 0.3, "max": 1.5, "start": 0.5}]' 'parameters[0].max = 1.5'
bad quantity 'd["targets"][0]["quantity"] = "theta_top_deg"' 'targets[0].quantity'
bad too_few 'd["parameters"].append({"key": "contact.friction_pw", "min": 0.1, "max": 0.8, "start": 0.4})' 'at least as many targets as parameters'
bad column 'd["targets"][0]["columns"]["value"] = "theta"' 'columns.value = "theta"'
bad endcap_on_slab 'd["targets"][0]["quantity"] = "theta_endcap_deg"; d["set"] = {"drum.axial_boundary": "periodic"}' 'periodic'
bad start 'd["parameters"][0]["start"] = 0.9' 'parameters[0].start'
bad not_numeric 'd["parameters"][0]["key"] = "drum.axial_boundary"' 'numeric'
echo "calibrate: all checks passed"
