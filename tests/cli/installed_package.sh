#!/usr/bin/env bash
# `cmake --install` gives a package a program of one's own builds against: example 1, built
# alone with find_package(repose COMPONENTS engine scene analysis) where VTK cannot be found,
# without OpenMP's compile flags forced on it, runs; the installed configs run their dry runs
# from the prefix; the installed Python module runs a tiny scene and reads it back as numpy.
set -euo pipefail
build=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$work/install.log")"
[ -x "$work/prefix/bin/repose" ] && [ -f "$work/prefix/include/repose/engine/engine.hpp" ] \
  && [ -f "$work/prefix/lib/cmake/repose/reposeConfig.cmake" ] || fail "the install lacks the program, a header or the package"
[ -f "$work/prefix/include/repose/version.hpp" ] && [ -f "$work/prefix/share/doc/repose/LICENSE" ] \
  || fail "the install lacks <repose/version.hpp> or the LICENSE"
cmake -S "$root/examples" -B "$work/b" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_DISABLE_FIND_PACKAGE_VTK=ON >"$work/configure.log" 2>&1 \
  || fail "configuring the examples against the install: $(tail -20 "$work/configure.log")"
cmake --build "$work/b" --target energy_observer >"$work/build.log" 2>&1 || fail "building example 1: $(tail -20 "$work/build.log")"
"$work/b/energy_observer" "$work/e.csv" 2>"$work/run.err" || fail "example 1 built against the install: $(cat "$work/run.err")"
[ "$(wc -l < "$work/e.csv")" -gt 5 ] || fail "example 1 wrote $(wc -l < "$work/e.csv") lines"
"$work/prefix/bin/repose" --version || fail "the installed repose"
if grep -rq -- "-fopenmp" "$work/b/CMakeFiles/energy_observer.dir/flags.make"; then
  fail "the installed engine forces -fopenmp on its consumer's compile"
fi
echo "ok: example 1 built against the installed package without VTK, and ran ($(tail -1 "$work/run.err"))"

# The installed configs from the prefix: a calibration's and a figure set's dry runs.
for f in configs/calibration/paper_mustard_screen.json configs/figures/quick.json; do
  "$work/prefix/bin/repose" check "$work/prefix/share/repose/$f" >"$work/check.out" 2>&1 \
    || fail "repose check of the installed $f: $(tail -5 "$work/check.out")"
  grep -q "estimated total" "$work/check.out" || fail "the installed $f's dry run: $(tail -3 "$work/check.out")"
done
echo "ok: the installed calibration and figure set run their dry runs from the prefix"

# The installed Python module: a tiny scene run, its snapshots read back as numpy arrays.
PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 - "$work/py" <<'PY' || fail "the installed Python module"
import sys, numpy, repose
scene = {"drum": {"radius_m": 0.015, "length_m": 0.016, "omega_rpm": 40},
         "grains": {"diameter_m": 0.002, "density_kg_m3": 1300}, "contact": {"stiffness_n_m": 1000},
         "phases": {"settle_max_s": 0.05, "transient_rev": 0.02, "measure_rev": 0.05},
         "output": {"snapshot_interval_s": 0.02, "snapshots": True}, "analysis": {"needs": ["theta_middle"]}}
r = repose.run(scene, out=sys.argv[1])
s = repose.read_snapshot(repose.read_run(sys.argv[1])["snapshot_files"][-1][1])
assert isinstance(s["position_m"], numpy.ndarray) and s["position_m"].shape == (r["derived"]["particles"], 3)
print("ok: the installed module ran %d grains (repose %s)" % (r["derived"]["particles"], repose.__version__))
PY
