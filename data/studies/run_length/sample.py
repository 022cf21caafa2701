#!/usr/bin/env python3
"""A sample of the paper campaign's kept points re-run with accuracy-driven lengths.

  python3 sample.py scenes    writes sample/scenes/<key>.json from data/studies/paper/cache
  python3 sample.py summary   compares sample/runs/<key>/result.json with the kept results:
                              writes sample/summary.json (read by summarize.py into README.md)

Each scene is the kept point's resolved scene with phases.length "accuracy": its targets are
the errors the kept run achieved (the middle angle's, the end caps', zeta's relative error),
its floors 0.25 + 0.5 revolutions, its ceilings the kept run's transient and twice its
measurement, at least 20 snapshots a revolution (the rules decide on 16 or more; the kept runs
took 10); it settles its own bed (the kept beds are not in git) with the bed's settle phase.
Standard library only.
"""
import glob, json, math, os, sys

here = os.path.dirname(os.path.abspath(__file__))
cache = os.path.join(here, "..", "paper", "cache")
# The 16 cheapest kept points with a CPU-time record: fig. angle's and fig. range's slabs and
# half drums (d = 4-14 mm, R = 3.5-10.5 cm, 19.1 rpm).
KEYS = ["da9ebf19ee91c792", "1ff79f589b716fe9", "cf76806d95381d37", "f2d0fd5e187e2599", "8140761bbc7907b6",
        "f0e9bfcc71350dc8", "d7ebded4571f5a88", "7f326c2fd424b862", "babf8aae0407009b", "8a3df27588fa9274",
        "6e730ceaa739104d", "844046ebcae89fa6", "1bb4c812157461ec", "03c4dab3ce9cba7d", "fac5fcddd18d253c",
        "fcaa66cc5bae5fab"]


def kept(key):
    return json.load(open(os.path.join(cache, "points", key, "result.json")))


def err(r, key):
    e = r.get(key)
    return e.get("err") if isinstance(e, dict) else None


def scene_of(key):
    r = kept(key)
    s = r["scene"]
    bed_key = os.path.basename(os.path.dirname(s["fill"]["from_bed"]))
    bed = json.load(open(os.path.join(cache, "beds", bed_key, "scene.json")))
    s["name"] = "sample_" + key
    s["fill"].pop("from_bed")
    ph = s["phases"]
    transient, measure = ph["transient_rev"], ph["measure_rev"]
    ph.update({"settle_max_s": bed["phases"]["settle_max_s"], "length": "accuracy",
               "transient_rev": 0.25, "transient_max_rev": transient,
               "measure_rev": min(0.5, measure), "measure_max_rev": 2 * measure})
    needs = s["analysis"]["needs"]
    an = s["analysis"]
    an["target_error_deg"] = err(r, "theta_middle_deg")
    if "theta_endcap" in needs or "profile" in needs:
        an["target_error_endcap_deg"] = err(r, "theta_endcap_deg")
    fit = r.get("fit") or {}
    an["target_error_zeta_rel"] = (fit["zeta_err_m"] / fit["zeta_m"]
                                   if "profile" in needs and fit.get("ok") and fit.get("zeta_m") else 0.0)
    # At least 20 snapshots a revolution: the rules decide on 16 or more.
    rev_s = 60.0 / abs(s["drum"]["omega_rpm"])
    s["output"] = {"snapshot_interval_s": min(s["output"]["snapshot_interval_s"], rev_s / 20), "snapshots": False,
                   "settled_bed": False}
    return s


def rotating_steps(r):
    return sum(v for k, v in r["cost"]["steps"].items() if k != "settle")


def summary():
    rows = []
    for key in KEYS:
        path = os.path.join(here, "sample", "runs", key, "result.json")
        if not os.path.exists(path):
            continue
        old, new = kept(key), json.load(open(path))
        row = {"key": key, "boundary": old["scene"]["drum"]["axial_boundary"],
               "d_mm": 1000 * old["scene"]["grains"]["diameter_m"], "R_cm": 100 * old["scene"]["drum"]["radius_m"],
               "kept_particle_steps": rotating_steps(old) * old["derived"]["particles"],
               "new_particle_steps": rotating_steps(new) * new["derived"]["particles"],
               "phases": new["run_length"]["phases"], "quantities": {}}
        needs = old["scene"]["analysis"]["needs"]
        names = ["theta_middle_deg"] + (["theta_endcap_deg"] if "theta_endcap" in needs or "profile" in needs else [])
        for q in names:
            a, b = old[q], new[q]
            if a.get("value") is None or b.get("value") is None:
                continue
            sigma = math.hypot(a["err"], b["err"])
            row["quantities"][q] = {"kept": [a["value"], a["err"]], "new": [b["value"], b["err"]],
                                    "difference": b["value"] - a["value"], "sigma": (b["value"] - a["value"]) / sigma}
        rows.append(row)
    if not rows:
        sys.exit("sample.py: no finished runs in sample/runs")
    sig = [q["sigma"] for r in rows for q in r["quantities"].values()]
    out = {"points": len(rows), "quantities": len(sig),
           "within_1_sigma": sum(abs(x) <= 1 for x in sig), "within_2_sigma": sum(abs(x) <= 2 for x in sig),
           "particle_steps_ratio": sum(r["new_particle_steps"] for r in rows) /
                                   sum(r["kept_particle_steps"] for r in rows),
           "rows": rows}
    json.dump(out, open(os.path.join(here, "sample", "summary.json"), "w"), indent=1)
    print("%d points, %d quantities: %d within 1 sigma, %d within 2; particle-steps %.2f of the kept runs'" %
          (out["points"], out["quantities"], out["within_1_sigma"], out["within_2_sigma"], out["particle_steps_ratio"]))


if __name__ == "__main__":
    if sys.argv[1:] == ["scenes"]:
        os.makedirs(os.path.join(here, "sample", "scenes"), exist_ok=True)
        for key in KEYS:
            json.dump(scene_of(key), open(os.path.join(here, "sample", "scenes", key + ".json"), "w"), indent=1)
    elif sys.argv[1:] == ["summary"]:
        summary()
    else:
        sys.exit(__doc__)
