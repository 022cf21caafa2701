"""`import repose` end to end on a tiny drum: scenes checked as `repose run` checks them, a run
with a Python observer and progress callback, snapshots as numpy arrays, run directories read
back, Ctrl-C that checkpoints and a resume that gives the same bits as a run never stopped,
and an observer's exception raised to the caller."""
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import repose

work = tempfile.mkdtemp()
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


scene = {
    "name": "python-tiny",
    "drum": {"radius_m": 0.015, "length_m": 0.016, "omega_rpm": 40},
    "grains": {"diameter_m": 0.002, "density_kg_m3": 1300},
    "contact": {"stiffness_n_m": 1000},
    "phases": {"settle_max_s": 0.1, "transient_rev": 0.05, "measure_rev": 0.15},
    "output": {"snapshot_interval_s": 0.02, "snapshots": True},
    "analysis": {"needs": ["theta_middle"]},
}

# Scenes: resolved with every default, bad values refused naming the key.
resolved = repose.load_scene(scene)
check(resolved["drum"]["radius_m"] == 0.015 and "restitution_pp" in resolved["contact"],
      "load_scene fills the defaults")
try:
    repose.load_scene(scene, ["drum.radius_m=-1"])
    check(False, "a negative radius is refused")
except ValueError as e:
    check("drum.radius_m" in str(e), "a negative radius is refused naming drum.radius_m: " + str(e))

# A run with an observer and a progress callback.
seen, progress = [], []
result = repose.run(scene, out=os.path.join(work, "a"),
                    observer=lambda s: seen.append((s["time_s"], s["position_m"].shape, s["id"].dtype)),
                    progress=lambda p: progress.append(p["phase"]))
check(result["theta_middle_deg"]["value"] is not None, "run returns result.json with an angle: %.2f deg"
      % result["theta_middle_deg"]["value"])
n = result["derived"]["particles"]
check(len(seen) > 0 and all(shape == (n, 3) for _, shape, _ in seen), "%d snapshots observed, %d grains each"
      % (len(seen), n))
check(len(progress) > 0, "progress called %d times" % len(progress))

# The run directory read back; a snapshot as arrays.
back = repose.read_run(os.path.join(work, "a"))
check(back["scene_hash"] == result["scene_hash"] and len(back["snapshot_files"]) > 0,
      "read_run: %d snapshot files" % len(back["snapshot_files"]))
s = repose.read_snapshot(back["snapshot_files"][-1][1])
check(s["position_m"].shape == (n, 3) and s["diameter_m"].shape == (n,) and np.all(s["diameter_m"] > 0),
      "read_snapshot: grains as numpy arrays")
check(abs(back["snapshot_files"][-1][0] - s["time_s"]) < 1e-9, "the PVD's times are the snapshots' own")

# Ctrl-C while the engine steps (sent from outside, as a terminal would): a checkpoint, then
# KeyboardInterrupt; the resume ends where a run never stopped ends, bit for bit.
longer = ["phases.measure_rev=1"]
straight = repose.run(scene, out=os.path.join(work, "straight"), overrides=longer)
killer = subprocess.Popen(["sh", "-c", "sleep 1; kill -INT %d" % os.getpid()])
try:
    repose.run(scene, out=os.path.join(work, "b"), overrides=longer)
    check(False, "Ctrl-C raises KeyboardInterrupt")
except KeyboardInterrupt as e:
    check(os.path.exists(os.path.join(work, "b", "checkpoint", "state.ckpt")),
          "Ctrl-C wrote a checkpoint and raised KeyboardInterrupt (%s)" % e)
killer.wait()
resumed = repose.run(resume=os.path.join(work, "b"))
check(resumed["theta_middle_deg"] == straight["theta_middle_deg"] and resumed["observed"] == straight["observed"],
      "the resumed run gives the same angle and steps as the run never stopped")

# An observer's exception reaches the caller.
def bad(s):
    raise RuntimeError("observer says no")


try:
    repose.run(scene, out=os.path.join(work, "c"), observer=bad)
    check(False, "an observer's exception is raised")
except RuntimeError as e:
    check("observer says no" in str(e), "an observer's exception is raised to the caller")

shutil.rmtree(work)
print("%d failed" % len(failures) if failures else "all passed")
sys.exit(1 if failures else 0)
