#!/usr/bin/env python3
"""The stopping-rule study's numbers, from its kept results: writes summary.json and README.md.

Truth: the mean middle angle of the fixed-length runs (1 revolution of transient, 4 averaged).
Coverage: the share of accuracy-driven runs whose stopped value lies within its own reported
error of that truth (a one-sigma interval covers 68 % when the error is honest).
Bias: the accuracy-driven runs' mean against the truth, with both means' errors.
Standard library only: python3 summarize.py
"""
import glob, json, math, os, statistics, sys

here = os.path.dirname(os.path.abspath(__file__))


def load(kind):
    out = []
    for path in sorted(glob.glob(os.path.join(here, "runs", kind + "_seed*", "result.json"))):
        r = json.load(open(path))
        m = r["theta_middle_deg"]
        phases = {p["name"]: p for p in r.get("run_length", {}).get("phases", [])}
        steps = r["observed"]["steps"]
        out.append({"seed": r["scene"]["seed"], "theta": m["value"], "err": m["err"], "snapshots": m["samples"],
                    "particle_steps": steps * r["derived"]["particles"],
                    "rotating_steps": sum(v for k, v in r["cost"]["steps"].items() if k != "settle"),
                    "transient_rev": phases.get("transient", {}).get("rev"),
                    "measure_rev": phases.get("measure", {}).get("rev"),
                    "transient_ended": phases.get("transient", {}).get("ended"),
                    "measure_ended": phases.get("measure", {}).get("ended"),
                    "target": r.get("run_length", {}).get("targets", {}).get("error_deg"),
                    "particles": r["derived"]["particles"]})
    return out


def wilson(k, n, z=1.0):
    """The Wilson score interval of a binomial share at z standard deviations."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (centre - half, centre + half)


def batch_summary(acc, truth, truth_se, fixed):
    covered = sum(abs(r["theta"] - truth) <= r["err"] for r in acc)
    lo, hi = wilson(covered, len(acc))
    acc_mean = statistics.mean(r["theta"] for r in acc)
    acc_se = statistics.stdev(r["theta"] for r in acc) / math.sqrt(len(acc))
    bias_err = math.hypot(acc_se, truth_se)
    return {
        "runs": len(acc), "target_error_deg": acc[0]["target"],
        "coverage": covered / len(acc), "covered": covered, "coverage_interval_1sigma": [lo, hi],
        "mean_deg": acc_mean, "mean_err_deg": acc_se,
        "spread_deg": statistics.stdev(r["theta"] for r in acc),
        "mean_reported_err_deg": statistics.mean(r["err"] for r in acc),
        "bias_deg": acc_mean - truth, "bias_err_deg": bias_err, "bias_sigma": (acc_mean - truth) / bias_err,
        "transient_rev_mean": statistics.mean(r["transient_rev"] for r in acc),
        "transient_rev_range": [min(r["transient_rev"] for r in acc), max(r["transient_rev"] for r in acc)],
        "measure_rev_mean": statistics.mean(r["measure_rev"] for r in acc),
        "measure_rev_range": [min(r["measure_rev"] for r in acc), max(r["measure_rev"] for r in acc)],
        "transient_ended": {k: sum(r["transient_ended"] == k for r in acc) for k in ("stationary", "ceiling")},
        "measure_ended": {k: sum(r["measure_ended"] == k for r in acc) for k in ("target", "ceiling")},
        "rotating_steps_ratio": statistics.mean(r["rotating_steps"] for r in acc) /
                                statistics.mean(r["rotating_steps"] for r in fixed),
    }


BATCHES = ["accuracy", "accuracy_fine"]


def main():
    fixed = load("fixed")
    batches = {name: load(name) for name in BATCHES}
    batches = {k: v for k, v in batches.items() if len(v) >= 2}
    if len(fixed) < 2 or not batches:
        sys.exit("summarize.py: too few finished runs (%d fixed; %s)" %
                 (len(fixed), ", ".join("%s %d" % (k, len(load(k))) for k in BATCHES)))
    truth = statistics.mean(r["theta"] for r in fixed)
    truth_se = statistics.stdev(r["theta"] for r in fixed) / math.sqrt(len(fixed))
    # The fixed runs' own errors, each against the mean of the other fixed runs.
    fixed_covered = 0
    for i, r in enumerate(fixed):
        others = statistics.mean(x["theta"] for j, x in enumerate(fixed) if j != i)
        fixed_covered += abs(r["theta"] - others) <= r["err"]
    every = [r for v in batches.values() for r in v]
    covered = sum(abs(r["theta"] - truth) <= r["err"] for r in every)
    summary = {
        "fixed_runs": len(fixed), "truth_deg": truth, "truth_err_deg": truth_se,
        "fixed_coverage": fixed_covered / len(fixed),
        "fixed_spread_deg": statistics.stdev(r["theta"] for r in fixed),
        "fixed_mean_err_deg": statistics.mean(r["err"] for r in fixed),
        "batches": {k: batch_summary(v, truth, truth_se, fixed) for k, v in batches.items()},
        "all_accuracy": {"runs": len(every), "covered": covered, "coverage": covered / len(every),
                         "coverage_interval_1sigma": list(wilson(covered, len(every)))},
        "runs": dict({"fixed": fixed}, **batches),
    }
    sample_path = os.path.join(here, "sample", "summary.json")
    if os.path.exists(sample_path):
        summary["campaign_sample"] = {k: v for k, v in json.load(open(sample_path)).items() if k != "rows"}
    with open(os.path.join(here, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
        f.write("\n")
    write_readme(summary)


def write_readme(s):
    f = lambda v, n=2: ("%." + str(n) + "f") % v
    pct = lambda v: "%.0f %%" % (100 * v)
    names = list(s["batches"])
    b = [s["batches"][k] for k in names]
    row = lambda label, cells: "| " + label + " | " + " | ".join(cells) + " |\n"
    table = row("", ["target +- %s deg (%d runs)" % (x["target_error_deg"], x["runs"]) for x in b])
    table += "|---|" + "---|" * len(b) + "\n"
    table += row("mean", ["%s +- %s deg" % (f(x["mean_deg"]), f(x["mean_err_deg"])) for x in b])
    table += row("bias against the truth", ["%s +- %s deg (%s sigma)" % (f(x["bias_deg"]), f(x["bias_err_deg"]),
                                                                       f(x["bias_sigma"], 1)) for x in b])
    table += row("**coverage**: within its own error of the truth",
                 ["**%d of %d = %s** (1-sigma interval %s-%s)" % (x["covered"], x["runs"], pct(x["coverage"]),
                                                                  pct(x["coverage_interval_1sigma"][0]),
                                                                  pct(x["coverage_interval_1sigma"][1])) for x in b])
    table += row("mean reported error / spread of the values",
                 ["%s / %s deg" % (f(x["mean_reported_err_deg"]), f(x["spread_deg"])) for x in b])
    table += row("transient (MSER) ended after", ["%s rev (%s-%s); stationary %d, ceiling %d" % (
        f(x["transient_rev_mean"]), f(x["transient_rev_range"][0]), f(x["transient_rev_range"][1]),
        x["transient_ended"]["stationary"], x["transient_ended"]["ceiling"]) for x in b])
    table += row("measurement ended after", ["%s rev (%s-%s); target %d, ceiling %d" % (
        f(x["measure_rev_mean"]), f(x["measure_rev_range"][0]), f(x["measure_rev_range"][1]),
        x["measure_ended"]["target"], x["measure_ended"]["ceiling"]) for x in b])
    table += row("rotating steps against a fixed run (1 + 4 rev)", [f(x["rotating_steps_ratio"]) for x in b])
    a = s["all_accuracy"]
    in_window = 0.60 <= a["coverage"] <= 0.76
    biased = [k for k, x in s["batches"].items() if abs(x["bias_sigma"]) >= 2]
    verdict = ("Over all %d accuracy-driven runs the coverage is **%s** (1-sigma interval %s-%s): %s the target "
               "window of 60-76 %%. %s" % (
                   a["runs"], pct(a["coverage"]), pct(a["coverage_interval_1sigma"][0]),
                   pct(a["coverage_interval_1sigma"][1]), "within" if in_window else "outside",
                   "No batch is biased by more than 2 sigma against the fixed runs' mean (the automatic transient "
                   "adds no bias beyond the error bar)." if not biased else
                   "Biased beyond 2 sigma: " + ", ".join(biased) + "."))
    ratios = ["fixed-length %s" % f(s["fixed_mean_err_deg"] / s["fixed_spread_deg"])] + [
        "+- %s deg %s" % (x["target_error_deg"], f(x["mean_reported_err_deg"] / x["spread_deg"])) for x in b]
    reading = ("Reported error over the spread of the values, batch by batch: %s. Where it is under 1 the block "
               "errors read low whatever the stopping rule (the fixed-length runs stop on no rule), so the "
               "under-coverage there is the block estimator's on long series, not only the stop's." % ", ".join(ratios))
    sample = ""
    if "campaign_sample" in s:
        c = s["campaign_sample"]
        sample = ("\n## The campaign's points re-run\n\n`sample.sh` re-ran %d of the paper campaign's kept points "
                  "(fig. angle's and fig. range's slabs and half drums, d = 4-14 mm, R = 3.5-10.5 cm) with targets "
                  "equal to the errors they achieved (`sample.py` says how): %d of %d quantities within 1 sigma "
                  "(combined errors) of the kept values, %d within 2; **%s of their particle-steps** in the rotating "
                  "phases (`sample/summary.json`, row by row): %s the goal of at most 60 %%. Most of them stop at the "
                  "rules' least length (16 snapshots and the last fifth held: 0.95 revolutions at 20 a revolution), "
                  "already below the kept error; the half drums, which must also reach their end caps' and zeta's targets, run longer.\n" % (
                      c["points"], c["within_1_sigma"], c["quantities"], c["within_2_sigma"],
                      pct(c["particle_steps_ratio"]), "within" if c["particle_steps_ratio"] <= 0.6 else "short of"))
    text = f"""# Stopping-rule study: accuracy-driven run lengths against fixed ones

*Generated by `summarize.py` from the kept results in `runs/` (and `sample/`); do not edit by hand.*

## Current result

{verdict}

The slab: the quickstart's drum (R = 3.5 cm, 20 rpm) as a periodic slab of 8 d,
{s["runs"]["fixed"][0]["particles"]} grains of `mustard_seeds_paper_calibrated`, k_n = 1000 N/m, t_c/20. The truth is the mean
of {s["fixed_runs"]} fixed-length runs (1 revolution of transient, 4 averaged) at other seeds:
**{f(s["truth_deg"])} +- {f(s["truth_err_deg"])} deg** (their spread {f(s["fixed_spread_deg"])} deg, their mean reported
error {f(s["fixed_mean_err_deg"])}; {pct(s["fixed_coverage"])} of them lie within their own error of the others' mean).
Accuracy-driven runs (floors 0.25 + 0.5 revolutions, ceilings 3 + 6):

{table}
{reading}
{sample}
## What was run

`run.sh` runs `scene_fixed.json` at seeds 201-208, `scene_accuracy.json` at seeds 101-124 and
`scene_accuracy_fine.json` at seeds 301-324 (`phases.length: "accuracy"`, the targets above),
one thread each; `summarize.py` reads their `result.json` files (kept in `runs/`) and writes
this README and `summary.json`. The rules are in `analysis/stationarity.hpp` (MSER) and
`analysis/run_length.hpp` (the block errors), described in `docs/run-length.md`.
"""
    with open(os.path.join(here, "README.md"), "w") as out:
        out.write(text)


if __name__ == "__main__":
    main()
