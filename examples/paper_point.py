"""Example 5: one point of the paper from Python. The paper's fig. fit point at about 19 rpm
(mustard seeds, R = 3.5 cm), run shortened as the quickstart test runs it (10 steps per
contact time, half a revolution of transient, one measured), its angle profile along the
axis plotted against the paper's value, and the numbers printed.

    PYTHONPATH=build/python /usr/bin/python3 examples/paper_point.py OUT_DIR

Writes OUT_DIR/run (the run directory) and OUT_DIR/paper_point.png (with matplotlib; without
it, OUT_DIR/paper_point.csv only)."""
import csv
import os
import sys

import repose

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
out = sys.argv[1] if len(sys.argv) > 1 else "runs/paper_point"
os.makedirs(out, exist_ok=True)

# The paper's simulated Theta(Omega) (fig. fit, digitized): the point nearest the run's speed.
with open(os.path.join(root, "data", "paper", "fig_fit.csv")) as f:
    rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#")) if r["series"] == "simulation"]
omega_rpm = 19.078
paper = min(rows, key=lambda r: abs(float(r["x"]) - omega_rpm))
paper_theta, paper_err = float(paper["y"]), float(paper["y_err_high"])

# The shipped quickstart scene at that speed; shortened, and without its renders (the Python
# module runs no renderer: `repose render` draws a finished run).
shortened = ["time.steps_per_contact=10", "phases.transient_rev=0.5", "phases.measure_rev=1"]
result = repose.run(os.path.join(root, "configs", "examples", "quickstart.json"), out=os.path.join(out, "run"),
                    overrides=["drum.omega_rpm=%g" % omega_rpm, "output.renders=[]"] + shortened, force=True,
                    progress=lambda p: print("\r[%s] %.0f %%" % (p["phase"], 100 * p["phase_time_s"] /
                                                                  max(p["phase_duration_s"], 1e-12)), end=""))
print()
middle = result["theta_middle_deg"]
profile = result["theta_profile"]["raw"]
print("Theta_middle = %.2f +- %.2f deg at %.1f rpm (shortened run: %s); the paper's simulation: %.2f +- %.2f deg"
      % (middle["value"], middle["err"], omega_rpm, ", ".join(shortened), paper_theta, paper_err))

with open(os.path.join(out, "paper_point.csv"), "w") as f:
    f.write("z_m,theta_deg,err_deg\n")
    for p in profile:
        f.write("%.6g,%s,%s\n" % (p["z_m"], p["theta_deg"], p["err_deg"]))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: wrote %s only" % os.path.join(out, "paper_point.csv"))
    sys.exit(0)
z = [100 * p["z_m"] for p in profile if p["theta_deg"] is not None]
theta = [p["theta_deg"] for p in profile if p["theta_deg"] is not None]
err = [p["err_deg"] or 0 for p in profile if p["theta_deg"] is not None]
fig, ax = plt.subplots(figsize=(6, 4), dpi=150)
ax.errorbar(z, theta, yerr=err, fmt="o", capsize=3, label=r"repose, $\Theta(z)$ (shortened run)")
ax.axhspan(paper_theta - paper_err, paper_theta + paper_err, color="0.8", label=r"paper's simulation, $\Theta$ at %.0f rpm" % omega_rpm)
ax.set_xlabel(r"$z$ (cm)")
ax.set_ylabel(r"$\Theta$ (deg)")
ax.set_title(r"Dynamic angle of repose along the axis, $\Omega$ = %.1f rpm" % omega_rpm)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "paper_point.png"))
print("wrote %s" % os.path.join(out, "paper_point.png"))
