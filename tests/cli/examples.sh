#!/usr/bin/env bash
# The examples run as a user runs them: 1 (an observer of one's own) writes a CSV of finite
# numbers, one row a snapshot; 2 (a sweep driver) fits its three speeds; 3 (a figure set for
# one's own material) draws its report; 4 (Python VTK) reads a run's snapshots.
set -euo pipefail
build=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$build/examples/energy_observer" "$work/energy.csv" 2>"$work/1.err" || fail "example 1: $(cat "$work/1.err")"
python3 - "$work/energy.csv" <<'PY' || fail "example 1's CSV"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) >= 5, len(rows)
assert all(math.isfinite(float(v)) for r in rows for v in r.values())
# The bed turns: its centre of mass leaves the vertical through the axis.
assert max(abs(float(r["centre_x_m"])) for r in rows) > 1e-4
PY
echo "ok: example 1 ($(($(wc -l < "$work/energy.csv") - 1)) snapshots: $(tail -1 "$work/1.err"))"

"$build/examples/sweep_fit" 20 40 60 >"$work/2.out" 2>"$work/2.err" || fail "example 2 exited $?: $(cat "$work/2.out" "$work/2.err")"
grep -q "fit Theta = Theta_c + alpha Omega^2: Theta_c = " "$work/2.out" || fail "example 2 printed no fit: $(cat "$work/2.out")"
echo "ok: example 2: $(tail -1 "$work/2.out")"

bash "$root/examples/my_material/run.sh" "$build/repose" "$work/mine" >"$work/3.out" 2>&1 || fail "example 3: $(tail -20 "$work/3.out")"
[ -f "$work/mine/report.html" ] && grep -q "theta_omega, quadratic, middle" "$work/3.out" || fail "example 3's report: $(tail -5 "$work/3.out")"
echo "ok: example 3: $(grep -c "Theta =" "$work/3.out") angles and their fits"

# Debian's python3 has VTK (python3-vtk9); a pyenv or venv python on PATH may not.
py=python3
python3 -c "import vtkmodules" 2>/dev/null || py=/usr/bin/python3
# A figure set keeps no snapshots; a run does.
run_dir="$work/run"
"$build/repose" run "$root/tests/calibration/tiny_scene.json" --out "$run_dir" --quiet --set phases.measure_rev=0.25 \
  || fail "the run for example 4"
"$py" "$root/examples/read_snapshots.py" "$run_dir" "$work/4.csv" >"$work/4.out" 2>&1 || fail "example 4: $(tail -5 "$work/4.out")"
[ "$(($(wc -l < "$work/4.csv") - 1))" = "$(ls "$run_dir"/snapshots/*.vtp | wc -l)" ] || fail "example 4 read $(wc -l < "$work/4.csv") rows"
echo "ok: example 4: $(head -1 "$work/4.out")"

# Example 5: one paper point from Python (the module in the build tree, Debian's Python).
PYTHONPATH="$build/python" /usr/bin/python3 "$root/examples/paper_point.py" "$work/point" >"$work/5.out" 2>&1 \
  || fail "example 5: $(tail -20 "$work/5.out")"
grep -q "Theta_middle = .* deg at 19.1 rpm" "$work/5.out" || fail "example 5 printed no angle: $(tail -5 "$work/5.out")"
[ -s "$work/point/paper_point.png" ] || fail "example 5 drew no plot: $(tail -5 "$work/5.out")"
echo "ok: example 5: $(grep "Theta_middle" "$work/5.out")"
