#!/usr/bin/env bash
# Bad scenes: a clear message naming the key, exit code 2, and no output directory that
# looks complete.
set -uo pipefail
repose=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() {  # name, scene JSON, expected message fragment
  local name=$1 json=$2 expect=$3
  printf '%s' "$json" > "$work/$name.json"
  "$repose" run "$work/$name.json" --out "$work/out-$name" --quiet 2> "$work/$name.err"
  local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL $name: exit code $rc, expected 2"; failures=$((failures+1)); return; fi
  if ! grep -qF -- "$expect" "$work/$name.err"; then
    echo "FAIL $name: message lacks '$expect': $(cat "$work/$name.err")"; failures=$((failures+1)); return
  fi
  if [ -e "$work/out-$name/result.json" ]; then echo "FAIL $name: left a result.json"; failures=$((failures+1)); return; fi
  echo "ok: $name -> $(cat "$work/$name.err")"
}
check unknown_key '{"drum": {"radius_mm": 0.03}}' 'drum.radius_mm: unknown key (did you mean "radius_m"?)'
check negative_radius '{"drum": {"radius_m": -0.035}}' 'drum.radius_m = -0.035: expected a number > 0'
check dt_above_bound '{"drum": {"length_m": 0.01}, "time": {"dt_s": 0.001}}' 'time.dt_s = 0.001: expected at most'
check malformed '{"drum": {"radius_m": 0.035,,}}' ':1:'
check wrong_type '{"grains": {"diameter_m": "2.5 mm"}}' 'grains.diameter_m = "2.5 mm": expected a number'
check fill_over_one '{"fill": {"fraction": 1.5}}' 'fill.fraction = 1.5'
check length_below_d '{"drum": {"length_m": 0.001}}' 'drum.length_m'
check both_dt '{"time": {"dt_s": 1e-6, "steps_per_contact": 20}}' 'not both'
check negative_dt '{"time": {"dt_s": -1e-6}}' 'time.dt_s = -1e-06'
check renders_not_list '{"output": {"renders": {"view": "endcap"}}}' 'output.renders = {'
check window_too_long '{"phases": {"measure_rev": 2}, "analysis": {"windows": [{"name": "w", "skip_rev": 1, "window_rev": 2}]}}' 'analysis.windows[0].window_rev = 2: expected a window inside the measurement: skip_rev + window_rev at most phases.measure_rev = 2'
check window_same_name '{"analysis": {"windows": [{"name": "w"}, {"name": "w", "window_rev": 1}]}}' 'analysis.windows[1].name = "w": expected a name no other window has'
check window_path_name '{"analysis": {"windows": [{"name": "../w"}]}}' 'analysis.windows[0].name = "../w": expected a file name'
check grain_outside '{"particles": [{"position_m": [0.1, 0, 0.01], "diameter_m": 0.002}]}' 'particles[0].position_m'
# Runs that cannot finish, flood the disk or the memory, or measure nothing: refused before
# anything is allocated (a drum of 1e30 m used to fill until memory ran out).
check huge_radius '{"drum": {"radius_m": 900}}' 'grains need about'
check huge_length '{"drum": {"length_m": 900}}' 'grains need about'
check many_grains '{"drum": {"radius_m": 0.5, "length_m": 1.0}}' 'expected at most 2e+07 (repose run --unlimited runs it anyway)'
check stiff_contact '{"contact": {"stiffness_n_m": 1e12}}' 'steps of dt ='
# Every number has a finite range, refused at its own key with its value in full precision.
check radius_1e30 '{"drum": {"radius_m": 1e30}}' 'drum.radius_m = 1e+30: expected a radius in metres in (0, 1000]'
check density_1e300 '{"grains": {"density_kg_m3": 1e300}}' 'grains.density_kg_m3 = 1e+300: expected a density in kg/m^3 in [1, 1e6]'
check stiffness_1e-300 '{"contact": {"stiffness_n_m": 1e-300}}' 'contact.stiffness_n_m = 1e-300: expected a stiffness in N/m'
check gravity_1e300 '{"gravity_m_s2": 1e300}' 'gravity_m_s2 = 1e+300: expected a magnitude in m/s^2 in [0, 1e5]'
check gravity_vector_1e300 '{"gravity_m_s2": [0, -1e300, 0]}' 'gravity_m_s2 = [0,-1e+300,0]: expected components in m/s^2'
check length_1e-300 '{"drum": {"length_m": 1e-300}}' 'drum.length_m = 1e-300: expected at least two of the largest grain diameters (0.005 m)'
check measure_rev_huge '{"phases": {"measure_rev": 1e300}}' 'phases.measure_rev = 1e+300: expected revolutions in [0, 1e6]'
# Analysis settings checked against the drum and the grains before anything runs.
check slice_2e-12 '{"analysis": {"slice_width_m": 2e-12}}' 'analysis.slice_width_m = 2e-12: expected a slice at least half a mean grain diameter wide (>= 0.00125 m)'
check slice_above_l '{"drum": {"length_m": 0.05}, "analysis": {"slice_width_m": 0.06}}' 'analysis.slice_width_m = 0.06: expected at most the modelled drum length (0.05 m)'
check drum_5d '{"drum": {"length_m": 0.0125, "axial_boundary": "caps"}, "analysis": {"slice_width_m": 0.005}}' 'cuts into 2 slice(s) of this width, so its middle would be its end-cap slice; expected at least 3 slices'
check column_1e-300 '{"analysis": {"column_width_m": 1e-300}}' 'analysis.column_width_m = 1e-300: expected a column at least a quarter of a mean grain diameter wide'
check column_wide '{"analysis": {"column_width_m": 0.5}}' 'analysis.column_width_m = 0.5: expected a column'
check window_slice '{"analysis": {"windows": [{"name": "w", "slice_width_m": 1e-9}]}}' 'analysis.windows[0].slice_width_m = 1e-09: expected a slice at least half'
check snapshot_below_dt '{"output": {"snapshot_interval_s": 1e-9}}' 'output.snapshot_interval_s = 1e-09 is shorter than the time step'
check snapshot_flood '{"output": {"snapshot_interval_s": 2e-5}, "phases": {"measure_rev": 10}}' 'snapshots: expected at most 1e+05'
check wall_too_fast '{"drum": {"omega_rpm": 1e6}}' 'drum.omega_rpm = 1e+06: the drum wall moves'
check nothing_to_measure '{"phases": {"measure_rev": 0}}' 'phases.measure_rev = 0: the analysis has no snapshot to measure'
check duplicate_key '{"contact": {"friction_pp": -5, "friction_pp": 0.01}}' 'contact.friction_pp appears twice in one object'
# A bad --set is an error too.
"$repose" run "$work/unknown_key.json" --out "$work/o" --set 'drum' 2>"$work/set.err"; rc=$?
if [ $rc -eq 0 ] || ! grep -q "KEY.PATH=VALUE" "$work/set.err"; then echo "FAIL bad --set ($rc): $(cat "$work/set.err")"; failures=$((failures+1)); else echo "ok: bad --set"; fi
# The watchdog: a grain that cannot be physical stops the run at once (exit 3), naming the
# grain, the step and the likely cause; no result.json.
printf '%s' '{"drum": {"radius_m": 0.05, "length_m": 0.1}, "gravity_m_s2": [0, 0, 0],
  "particles": [{"position_m": [0, 0, 0.05], "velocity_m_s": [2e6, 0, 0], "diameter_m": 0.002}]}' > "$work/runaway.json"
"$repose" run "$work/runaway.json" --out "$work/out-runaway" --quiet 2>"$work/runaway.err"; rc=$?
if [ $rc -ne 3 ] || ! grep -q "grain 0 at step 1" "$work/runaway.err" || ! grep -q "likely cause" "$work/runaway.err" \
   || [ -e "$work/out-runaway/result.json" ]; then
  echo "FAIL watchdog ($rc): $(cat "$work/runaway.err")"; failures=$((failures+1))
else echo "ok: watchdog -> $(cat "$work/runaway.err")"; fi
# A scene name cannot steer output outside --out (names never become paths).
printf '%s' '{"name": "../../escaped", "drum": {"length_m": 0.01}, "fill": {"fraction": 0.05},
  "phases": {"settle_max_s": 0.01, "transient_rev": 0.001, "measure_rev": 0.002}, "output": {"snapshot_interval_s": 0.001}}' > "$work/escape.json"
mkdir -p "$work/deep/a/b"
(cd "$work/deep/a/b" && "$repose" run "$work/escape.json" --out run --quiet) 2>"$work/escape.err"; rc=$?
if [ $rc -ne 0 ] || [ -n "$(ls "$work/deep" | grep -v '^a$')" ] || [ -n "$(ls "$work/deep/a" | grep -v '^b$')" ] || [ "$(ls "$work/deep/a/b")" != run ]; then
  echo "FAIL output confined to --out ($rc): $(cat "$work/escape.err"); $(find "$work/deep")"; failures=$((failures+1))
else echo "ok: a scene named ../../escaped wrote only inside --out"; fi
# A run that finishes but measures no angle (a bed too thin for a surface) has no regime, says
# so, and exits 5 with its result.json.
printf '%s' '{"drum": {"radius_m": 0.015, "length_m": 0.016}, "grains": {"diameter_m": 0.002}, "fill": {"fraction": 0.01},
  "phases": {"settle_max_s": 0.05, "transient_rev": 0.05, "measure_rev": 0.1}, "output": {"snapshot_interval_s": 0.03}}' > "$work/thin.json"
"$repose" run "$work/thin.json" --out "$work/out-thin" --quiet 2>"$work/thin.err"; rc=$?
if [ $rc -ne 5 ] || ! grep -q "no angle was measured" "$work/thin.err"    || ! python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['regime'] is None" "$work/out-thin/result.json"; then
  echo "FAIL no angle ($rc): $(cat "$work/thin.err")"; failures=$((failures+1))
else echo "ok: no angle -> exit 5, regime null: $(cat "$work/thin.err")"; fi
# A run whose gravity lies along the axis has no free surface: `repose measure` and `repose
# render` refuse its snapshots, naming the field data, exit 2 (they used to print angles).
printf '%s' '{"drum": {"radius_m": 0.02, "length_m": 0.02}, "gravity_m_s2": [0, 0, -9.81],
  "particles": [{"position_m": [0, -0.01, 0.01], "diameter_m": 0.002}, {"position_m": [0.005, -0.01, 0.01], "diameter_m": 0.002}],
  "phases": {"transient_rev": 0, "measure_rev": 0.01}, "output": {"snapshot_interval_s": 0.001}}' > "$work/axial.json"
"$repose" run "$work/axial.json" --out "$work/out-axial" --quiet 2>/dev/null
for cmd in "measure $work/out-axial" "render $work/out-axial --view endcap --out $work/axial.png"; do
  # shellcheck disable=SC2086
  "$repose" $cmd >/dev/null 2>"$work/axial.err"; rc=$?
  if [ $rc -ne 2 ] || ! grep -q "has no component across the drum's axis" "$work/axial.err"; then
    echo "FAIL repose $cmd on axial gravity: exit $rc: $(cat "$work/axial.err")"; failures=$((failures+1))
  else echo "ok: repose ${cmd%% *} on a snapshot of axial gravity -> $(cat "$work/axial.err")"; fi
done
# The command line: no command, an unknown command or option, a missing or directory scene path: exit 2,
# said plainly (an unknown option is named, not the word after it taken for a missing file).
for args in "" "--bogus" "run --bogus x" "figures --bogus=1 x --out y" "foo" "foo --help" "run $work/missing.json --out $work/o2" "run $work --out $work/o3" "render $work --view endcap --index -1 --out $work/x.png"; do
  # shellcheck disable=SC2086
  "$repose" $args >"$work/cli.out" 2>"$work/cli.err"; rc=$?
  case "$args" in "") want="give a command (run, ";; *bogus*) want="unknown option --bogus";; foo*) want="unknown command foo";; *missing*) want="missing.json";; *index*) want="--index";; *) want="directory";; esac
  if [ $rc -ne 2 ] || ! grep -qF -- "$want" "$work/cli.err"; then
    echo "FAIL repose $args: exit $rc: $(cat "$work/cli.err" "$work/cli.out" | head -c 300)"; failures=$((failures+1))
  else echo "ok: repose $args -> $(head -1 "$work/cli.err")"; fi
done
# repose check: a scene, a figure set and a calibration checked, nothing run; a bad one exit 2 naming the key.
root=$(cd "$(dirname "$0")/../.." && pwd)
for args in "$root/configs/examples/quickstart.json:valid scene" "$root/tests/figures/tiny.json:estimated total" \
            "$root/configs/calibration/paper_mustard_screen.json:estimated total"; do
  rc=0; "$repose" check "${args%%:*}" >"$work/check.out" 2>&1 || rc=$?
  if [ $rc -ne 0 ] || ! grep -qF -- "${args##*:}" "$work/check.out"; then
    echo "FAIL repose check ${args%%:*}: exit $rc: $(tail -3 "$work/check.out")"; failures=$((failures+1))
  else echo "ok: repose check $(basename "${args%%:*}") -> $(grep -F -- "${args##*:}" "$work/check.out" | head -1 | cut -c1-100)"; fi
done
rc=0; "$repose" check "$root/configs/examples/quickstart.json" --set drum.radius_m=-2 >"$work/check.out" 2>&1 || rc=$?
if [ $rc -ne 2 ] || ! grep -q "drum.radius_m = -2: expected a number > 0" "$work/check.out"; then
  echo "FAIL repose check of a bad scene: exit $rc: $(cat "$work/check.out")"; failures=$((failures+1))
else echo "ok: repose check of a bad scene -> exit 2: $(tail -1 "$work/check.out")"; fi
[ $failures -eq 0 ] && echo "all passed" || { echo "$failures failed"; exit 1; }
