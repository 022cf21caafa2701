#!/usr/bin/env bash
# Figure sets end to end (tests/figures/tiny.json: 3 points of 1.2 cm drums, ~10 s):
# the set runs, draws and reports; a second session runs nothing; one changed sweep value
# runs one point; a session stopped by SIGTERM, or killed by SIGKILL, resumes from the
# runs' checkpoints; 2 MPI ranks give the same values.json as 1 process; bad sets fail
# before anything runs.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'pkill -f "$work" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tiny=$root/tests/figures/tiny.json

# Writes a variant of tiny.json: $1 = output file, $2 = Python statements on the document d.
variant() {
  python3 - "$tiny" "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(d, open(sys.argv[2], "w"), indent=1)
PY
}
# values.json of two sessions agree on everything outside "cost".
same_values() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
a.pop("cost"); b.pop("cost")
if a != b:
    for k in a:
        if a[k] != b.get(k): print("differs:", k)
    sys.exit(1)
PY
}

# ---- 1. End to end.
"$repose" figures "$tiny" --out "$work/a" --progress-every-minutes 0.005 2>"$work/a.err" \
  || fail "first session exited $?: $(cat "$work/a.err")"
# While points run, the session says how far each is and how long the rest will take.
grep -Eq "running .*: \[(settle|transient|measure)\] .* simulated" "$work/a.err" \
  || fail "no running point's progress: $(cat "$work/a.err")"
grep -Eq "done; [0-9]+ to go, about [0-9.]+ (s|min|h) " "$work/a.err" || fail "no session ETA: $(cat "$work/a.err")"
for f in report.html report.md values.json figures/theta_omega.png figures/theta_omega.svg figures/theta_d.png \
         figures/theta_d.svg figures/profiles.png figures/images_0_endcap.png figures/images_1_middle.png; do
  [ -s "$work/a/$f" ] || fail "missing $f"
done
python3 - "$work/a/values.json" <<'PY' || fail "values.json contract"
import json, math, sys
v = json.load(open(sys.argv[1]))
assert len(v["points"]) == 3, len(v["points"])
for p in v["points"]:
    assert p["ok"], p
    t = p["theta_middle_deg"]["value"]
    assert t is not None and 25 < t < 65, p
figs = {f["id"]: f for f in v["figures"]}
assert set(figs) == {"theta_omega", "theta_d", "profiles", "images"}, set(figs)
for f in figs.values():
    assert not f["empty"], f
sim = [s for s in figs["theta_omega"]["series"] if s["role"] == "simulation"]
assert len(sim) == 2 and all(len(s["x"]) == 2 for s in sim), sim
roles = {s["role"] for s in figs["theta_omega"]["series"]}
assert {"simulation", "paper", "theory"} <= roles, roles
assert len(figs["images"]["images"]) == 2
assert len(v["cost"]["beds"]) == 2          # the omega points share one bed, the size point has its own
assert not any(p["cached"] for p in v["cost"]["points"])
PY
grep -q '<img src="figures/theta_omega.png"' "$work/a/report.html" || fail "report.html does not show the figure"
grep -q 'Resolved scenes' "$work/a/report.md" || fail "report.md has no scenes"
python3 -c "import sys, xml.dom.minidom as m; d = m.parse(sys.argv[1]); assert len(d.getElementsByTagName('path')) > 10" \
  "$work/a/figures/theta_omega.svg" || fail "the SVG is not a drawing"
# The PDF for print keeps its text as text (a font, the axis title as a string).
head -c 8 "$work/a/figures/theta_omega.pdf" | grep -q "%PDF" && grep -aq "/BaseFont" "$work/a/figures/theta_omega.pdf" \
  || fail "figures/theta_omega.pdf is not a PDF with text"
echo "ok: end to end"

# ---- 2. Again: everything from the cache, the same values.
"$repose" figures "$tiny" --out "$work/a" 2>"$work/a2.err" || fail "second session exited $?"
if grep -q "started" "$work/a2.err"; then fail "the second session ran something: $(cat "$work/a2.err")"; fi
python3 -c "import json, sys; assert all(p['cached'] for p in json.load(open(sys.argv[1]))['cost']['points'])" "$work/a/values.json" \
  || fail "points not marked cached"
cp "$work/a/values.json" "$work/a_values.json"
echo "ok: cache hit"

# ---- 2e. A settled bed is only a means to its points: with its points all done, a cache
# without it (a study that keeps its beds out of git, in a new checkout: the bed's result.json
# stays, the record of its cost, its settled_bed.vtp does not) is complete.
# The dry run calls it not needed, a session runs nothing and writes the complete report; with
# one of its points gone it is needed again, and settled before that point.
cp -r "$work/a/cache" "$work/nb_cache"
bed=$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['cost']['beds'][0]['key'])" "$work/a/values.json")
rm "$work/nb_cache/beds/$bed/settled_bed.vtp"
"$repose" figures "$tiny" --out "$work/nb" --cache "$work/nb_cache" --dry-run >"$work/nb.dry" 2>&1 || fail "the dry run without a bed exited $?"
grep -Eq "bed +$bed +not needed" "$work/nb.dry" || fail "the dry run does not call the bed not needed: $(cat "$work/nb.dry")"
grep -q "(0 core-hours not in the cache)" "$work/nb.dry" || fail "the dry run counts the bed as left: $(cat "$work/nb.dry")"
"$repose" figures "$tiny" --out "$work/nb" --cache "$work/nb_cache" 2>"$work/nb.err" || fail "the session without a bed exited $?: $(cat "$work/nb.err")"
if grep -q "started" "$work/nb.err"; then fail "a bed whose points are done was settled again: $(cat "$work/nb.err")"; fi
grep -q "1 settled bed(s) not settled again" "$work/nb.err" || fail "the session does not say it left the bed: $(cat "$work/nb.err")"
[ -s "$work/nb/report.html" ] && [ ! -e "$work/nb/so_far" ] || fail "the set without its bed did not get its complete report"
same_values "$work/a_values.json" "$work/nb/values.json" || fail "the values without the bed differ"
python3 - "$work/nb/values.json" "$bed" <<'PY' || fail "values.json does not record the bed as not needed"
import json, sys
beds = {b["key"]: b for b in json.load(open(sys.argv[1]))["cost"]["beds"]}
assert beds[sys.argv[2]]["not_needed"] and beds[sys.argv[2]]["ok"] and not beds[sys.argv[2]]["cached"], beds
assert not any(b["not_needed"] for k, b in beds.items() if k != sys.argv[2]), beds
PY
taker=$(grep -l "$bed" "$work"/nb_cache/points/*/scene.json | head -1)
rm -rf "$(dirname "$taker")"
"$repose" figures "$tiny" --out "$work/nb" --cache "$work/nb_cache" --dry-run 2>&1 | grep -Eq "bed +$bed +to run" \
  || fail "with a point of it gone, the dry run does not list the bed to run"
"$repose" figures "$tiny" --out "$work/nb" --cache "$work/nb_cache" 2>"$work/nb2.err" || fail "the session re-running a point exited $?"
[ "$(grep -c "started" "$work/nb2.err")" = 2 ] && grep -q "started settled bed $bed" "$work/nb2.err" \
  || fail "expected the bed and its point to run: $(cat "$work/nb2.err")"
same_values "$work/a_values.json" "$work/nb/values.json" || fail "the re-settled bed's point gives other values"
echo "ok: a bed whose points are done is not settled again; one whose point is gone is"

# ---- 2d. A set's shortcut: its bias is drawn from two cached points (30 rpm standing in for
# 50), tabulated and noted under the figure that draws its takers; nothing runs.
variant "$work/shortcut.json" 'd["shortcuts"] = [{"name": "a slower drum", "quantity": "theta_endcap", "shortcut": {"sweep": "omega", "at": {"drum.omega_rpm": 30}}, "reference": {"sweep": "omega", "at": {"drum.omega_rpm": 50}}, "affects": ["omega"]}]'
"$repose" figures "$work/shortcut.json" --out "$work/sc" --cache "$work/a/cache" 2>"$work/sc.err" || fail "the set with a shortcut exited $?: $(cat "$work/sc.err")"
if grep -q "started" "$work/sc.err"; then fail "the shortcut ran something: $(cat "$work/sc.err")"; fi
grep -q "Shortcuts: their bias, measured" "$work/sc/report.md" || fail "no shortcut table in the report"
grep -q 'shortcut "a slower drum" (points of omega): bias of theta_endcap' "$work/sc/report.md" || fail "no shortcut note under the figure"
python3 - "$work/sc/values.json" <<'PY' || fail "the shortcut's bias in values.json"
import json, math, sys
v = json.load(open(sys.argv[1]))
sc = v["shortcuts"][0]
by = {p["label"]: p for p in v["points"]}
a, b = by["omega: drum.omega_rpm = 30"]["theta_endcap_deg"], by["omega: drum.omega_rpm = 50"]["theta_endcap_deg"]
assert sc["state"] == "measured", sc
assert abs(sc["bias"] - (a["value"] - b["value"])) < 1e-12, (sc, a, b)
assert abs(sc["bias_err"] - math.hypot(a["err"], b["err"])) < 1e-12
PY
echo "ok: a shortcut's bias from two cached points, in the table and beside its figure"

# ---- 2a. A cache entry that cannot be believed is set aside and run again: an empty
# result.json, and one point's result copied over another's.
cp -r "$work/a/cache" "$work/c_cache"
mapfile -t cached < <(ls -d "$work/c_cache"/points/*/ | sort)
echo '{}' > "${cached[0]}result.json"
cp "${cached[2]}result.json" "${cached[1]}result.json"
"$repose" figures "$tiny" --out "$work/c" --cache "$work/c_cache" 2>"$work/c.err" || fail "the session with a bad cache exited $?: $(cat "$work/c.err")"
[ "$(grep -c "set aside as rejected_result.json" "$work/c.err")" = 2 ] || fail "expected 2 entries set aside: $(cat "$work/c.err")"
grep -q "another scene" "$work/c.err" || fail "the swapped result is not called another scene's: $(cat "$work/c.err")"
[ -f "${cached[0]}rejected_result.json" ] && [ -f "${cached[1]}rejected_result.json" ] || fail "the rejected results were not kept"
python3 - "$work/a_values.json" "$work/c/values.json" <<'PY' || fail "the values after recomputing differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for v in (a, b):
    v.pop("cost", None)
    v.pop("generated_utc", None)
assert a == b, [k for k in a if a[k] != b.get(k)]
PY
echo "ok: an empty and a swapped cached result are set aside and recomputed to the same values"

# ---- 2f. A cached result proves what it is: an angle edited after the run (its checksum), one
# deleted, one made a string and one of 1e200 (with the checksum dropped, as a build before
# checksums wrote them) are each not cached by the dry run, set aside and run again.
tamper() {  # cache dir, point index, Python statements on the result r
  local f
  f=$(ls -d "$1"/points/*/ | sort | sed -n "$(($2 + 1))p")result.json
  python3 - "$f" "$3" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
exec(sys.argv[2])
json.dump(r, open(sys.argv[1], "w"), indent=2)
PY
}
cp -r "$work/a/cache" "$work/t_cache"
tamper "$work/t_cache" 0 'r["theta_middle_deg"]["value"] = 77.7'
tamper "$work/t_cache" 1 'r.pop("checksum"); del r["theta_middle_deg"]'
tamper "$work/t_cache" 2 'r.pop("checksum"); r["theta_endcap_deg"]["value"] = "41.2"'
"$repose" figures "$tiny" --out "$work/t" --cache "$work/t_cache" --dry-run >"$work/t.dry" 2>&1 || fail "the dry run over an edited cache exited $?"
[ "$(grep -c "point .* cache rejected" "$work/t.dry")" = 3 ] || fail "the dry run calls edited results cached: $(cat "$work/t.dry")"
"$repose" figures "$tiny" --out "$work/t" --cache "$work/t_cache" 2>"$work/t.err" || fail "the session over an edited cache exited $?: $(cat "$work/t.err")"
grep -q "its checksum does not match its content" "$work/t.err" || fail "the edited angle is not caught by its checksum: $(cat "$work/t.err")"
grep -q "its theta_middle_deg is missing" "$work/t.err" || fail "the deleted angle is not named: $(cat "$work/t.err")"
grep -q "its theta_endcap_deg.value is a string" "$work/t.err" || fail "the string angle is not named: $(cat "$work/t.err")"
[ "$(grep -c "set aside as rejected_result.json" "$work/t.err")" = 3 ] || fail "expected 3 entries set aside: $(cat "$work/t.err")"
same_values "$work/a_values.json" "$work/t/values.json" || fail "the values after the edited cache differ"
tamper "$work/t_cache" 0 'r.pop("checksum"); r["theta_middle_deg"]["value"] = 1e200'
"$repose" figures "$tiny" --out "$work/t" --cache "$work/t_cache" --dry-run >"$work/t.dry" 2>&1 || fail "the dry run over 1e200 exited $?"
[ "$(grep -c "point .* cache rejected" "$work/t.dry")" = 1 ] || fail "the dry run calls an angle of 1e200 cached: $(cat "$work/t.dry")"
"$repose" figures "$tiny" --out "$work/t" --cache "$work/t_cache" 2>"$work/t.err" || fail "the session over 1e200 exited $?: $(cat "$work/t.err")"
grep -q "theta_middle_deg.value = 1e+200 lies outside \[0, 90\] deg" "$work/t.err" || fail "1e200: $(cat "$work/t.err")"
same_values "$work/a_values.json" "$work/t/values.json" || fail "the values after 1e200 differ"
echo "ok: edited, deleted, mistyped and absurd cached angles are set aside and run again"

# ---- 2b. Drawing another build's runs: --results-revision keys the cache by that revision.
# This build's own revision draws the same report from the cache; a revision with no runs
# there is refused, naming how many are missing, and nothing is run or written.
own=$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['results_revision'])" "$work/a/values.json")
"$repose" figures "$tiny" --out "$work/a3" --cache "$work/a/cache" --results-revision "$own" 2>"$work/a3.err" \
  || fail "--results-revision of this build's own runs exited $?: $(cat "$work/a3.err")"
if grep -q "started" "$work/a3.err"; then fail "--results-revision ran something"; fi
same_values "$work/a_values.json" "$work/a3/values.json" || fail "--results-revision drew other values"
set +e
"$repose" figures "$tiny" --out "$work/a4" --cache "$work/a/cache" --results-revision 0000000000000000 2>"$work/a4.err"
rc=$?
set -e
[ $rc = 1 ] || fail "a revision with no runs exited $rc"
grep -q "5 of 5 runs are not in the cache" "$work/a4.err" || fail "refusal does not count the missing runs: $(cat "$work/a4.err")"
[ ! -e "$work/a4" ] || fail "a refused session wrote $work/a4"
echo "ok: --results-revision draws the runs of the revision it names, and runs nothing"

# ---- 2c. Continuing another build's cache: --adopt-revision re-runs the cheapest cached point
# and goes on only if this build gives the same bits (here this build's own revision: the
# re-run must match); a cached result whose number was edited is refused, naming the key.
cp -r "$work/a/cache" "$work/adopt_cache"
"$repose" figures "$tiny" --out "$work/adopt" --cache "$work/adopt_cache" --adopt-revision "$own" --dry-run 2>/dev/null \
  | grep -q "a session first re-runs size: grains.diameter_m = 0.0025" || fail "the dry run does not say which point the check re-runs"
"$repose" figures "$tiny" --out "$work/adopt" --cache "$work/adopt_cache" --adopt-revision "$own" 2>"$work/adopt.err" \
  || fail "--adopt-revision of identical runs exited $?: $(tail -4 "$work/adopt.err")"
grep -q "identical to the run of revision $own" "$work/adopt.err" || fail "--adopt-revision did not verify: $(cat "$work/adopt.err")"
[ "$(grep -c "started" "$work/adopt.err")" = 1 ] || fail "--adopt-revision should run one point (the check): $(cat "$work/adopt.err")"
python3 - "$work/adopt/values.json" <<'PY' || fail "values.json does not record the adoption"
import json, sys
v = json.load(open(sys.argv[1]))
assert any("--adopt-revision" in w for w in v["warnings"]), v["warnings"]
PY
verified=$(ls -d "$work/adopt_cache"/verify/*/*/ | head -1)
# An earlier build that lacked an observable (its results have no wall_slip): what it wrote is
# identical, so its runs are adopted, and the check names what this build adds. The point was
# also first run under another set's name (a point two sets share): a name is not physics.
cp -r "$work/adopt_cache" "$work/adopt_older_cache"
python3 - "$work/adopt_older_cache/points/$(basename "$verified")/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
del r["wall_slip"]
for k in ("checksum", "run_id"): del r[k]  # nor did such a build write these
r["scene"]["name"] = "another_set/" + r["scene"]["name"].split("/")[-1]
json.dump(r, open(sys.argv[1], "w"))
PY
"$repose" figures "$tiny" --out "$work/adopt_older" --cache "$work/adopt_older_cache" --adopt-revision "$own" 2>"$work/adopt_older.err" \
  || fail "--adopt-revision of a build without wall_slip exited $?: $(tail -4 "$work/adopt_older.err")"
grep -q "this build also writes /wall_slip" "$work/adopt_older.err" || fail "the adoption does not name the added key: $(cat "$work/adopt_older.err")"
echo "ok: a build that adds an observable adopts the runs of one without it (run under another set's name), and says what it adds"
python3 - "$work/adopt_cache/points/$(basename "$verified")/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["theta_middle_deg"]["value"] += 0.25
del r["checksum"]  # as a build before checksums wrote it (with one, the cache check refuses the edit: 2f)
json.dump(r, open(sys.argv[1], "w"))
PY
set +e
"$repose" figures "$tiny" --out "$work/adopt2" --cache "$work/adopt_cache" --adopt-revision "$own" 2>"$work/adopt2.err"
rc=$?
set -e
[ $rc = 1 ] || fail "an edited cached result was adopted (exit $rc): $(cat "$work/adopt2.err")"
grep -q "theta_middle_deg/value" "$work/adopt2.err" || fail "the refusal does not name the key: $(cat "$work/adopt2.err")"
if grep -q "started" "$work/adopt2.err"; then fail "the second check re-ran instead of comparing the kept re-run"; fi
echo "ok: --adopt-revision continues a cache only after a bit-identical re-run"

# ---- 3. One sweep value changed: one point runs (its bed is shared with the other speed).
variant "$work/changed.json" 'd["sweeps"][0]["vary"]["drum.omega_rpm"] = [35, 50]; d["figures"][2]["at"] = {"drum.omega_rpm": 35}'
"$repose" figures "$work/changed.json" --out "$work/b" --cache "$work/a/cache" 2>"$work/b.err" || fail "changed set exited $?"
n=$(grep -c "started" "$work/b.err" || true)
[ "$n" = 1 ] || fail "expected 1 run for one changed value, saw $n: $(cat "$work/b.err")"
grep -q "started omega: drum.omega_rpm = 35" "$work/b.err" || fail "the wrong point ran"
echo "ok: one changed value runs one point"

# ---- 3a. Two sets in one call share the cache: the dry run counts their shared runs once
# (tiny's 3 points and 2 beds, and the changed set's one new point), and the run writes one
# report per set, OUT/<set's file name>, running nothing that is cached.
"$repose" figures "$tiny" "$work/changed.json" --out "$work/two" --cache "$work/a/cache" --dry-run >"$work/two_dry.txt" 2>&1 \
  || fail "two sets, dry run, exited $?: $(cat "$work/two_dry.txt")"
grep -q "== all 2 sets together: 6 runs and beds, each counted once" "$work/two_dry.txt" || fail "the total does not count shared runs once: $(grep '^==' "$work/two_dry.txt")"
grep -q "(0 core-hours not in the cache" "$work/two_dry.txt" || fail "cached runs counted as to run: $(grep '^==' "$work/two_dry.txt")"
grep -Eq "^== measured: 6 finished runs took [0-9.e+-]+ core-hours by their own cost records" "$work/two_dry.txt" \
  || fail "the dry run does not add up the finished runs' own cost: $(grep '^==' "$work/two_dry.txt")"
[ ! -e "$work/two" ] || fail "the dry run wrote $work/two"
"$repose" figures "$tiny" "$work/changed.json" --out "$work/two" --cache "$work/a/cache" 2>"$work/two.err" || fail "two sets exited $?: $(cat "$work/two.err")"
if grep -q "started" "$work/two.err"; then fail "two cached sets ran something: $(cat "$work/two.err")"; fi
[ -s "$work/two/tiny/report.html" ] && [ -s "$work/two/changed/report.html" ] || fail "no report per set in $work/two"
same_values "$work/a_values.json" "$work/two/tiny/values.json" || fail "the first set of two drew other values"
# The campaign's summary: both sets complete, each set's comparisons as its values.json has them.
[ -s "$work/two/campaign.md" ] && [ -s "$work/two/campaign.html" ] || fail "no campaign summary in $work/two"
python3 - "$work/two" <<'PY' || fail "the campaign summary"
import json, sys
c = json.load(open(sys.argv[1] + "/campaign.json"))
assert [s["name"] for s in c["sets"]] == ["tiny", "changed"], c["sets"]
assert all(s["report"] == "complete" and s["pending"] == 0 for s in c["sets"]), c["sets"]
v = json.load(open(sys.argv[1] + "/tiny/values.json"))
mine = [(f["id"], x["series"], x["chi2"]) for f in v["figures"] for x in f["comparisons"]]
assert [(x["figure"], x["series"], x["chi2"]) for x in c["sets"][0]["comparisons"]] == mine
once = {p["key"]: p["core_seconds"] for s in ("tiny", "changed") for p in json.load(open(f"{sys.argv[1]}/{s}/values.json"))["cost"]["points"]}
assert abs(c["core_seconds_points_once"] - sum(once.values())) < 1e-6
PY
echo "ok: two sets in one call, one cache, a report each and a campaign summary"

# ---- 3b. A campaign under --adopt-revision verifies once, over all its sets: a set with no
# cached point of its own (a new speed) runs under the adopted revision once the other set's
# cheapest point has re-run bit for bit; the dry run names that point and its set.
cp -r "$work/a/cache" "$work/adopt3_cache"
variant "$work/fresh.json" 'd["sweeps"] = [{"name": "omega", "vary": {"drum.omega_rpm": [60]}}]; d["figures"] = [{"kind": "profiles"}]'
"$repose" figures "$tiny" "$work/fresh.json" --out "$work/adopt3" --cache "$work/adopt3_cache" --adopt-revision "$own" \
  --dry-run >"$work/adopt3_dry.txt" 2>&1 || fail "campaign adoption dry run exited $?: $(cat "$work/adopt3_dry.txt")"
grep -q "a session first re-runs size: grains.diameter_m = 0.0025 of $tiny" "$work/adopt3_dry.txt" \
  || fail "the campaign dry run does not name the check's point and set: $(cat "$work/adopt3_dry.txt")"
if grep -q "would refuse" "$work/adopt3_dry.txt"; then fail "the dry run refuses a set the campaign's check covers"; fi
"$repose" figures "$tiny" "$work/fresh.json" --out "$work/adopt3" --cache "$work/adopt3_cache" --adopt-revision "$own" \
  2>"$work/adopt3.err" || fail "campaign adoption exited $?: $(tail -4 "$work/adopt3.err")"
[ "$(grep -c "checking this build on one cached point" "$work/adopt3.err")" = 1 ] || fail "the campaign verified more than once: $(cat "$work/adopt3.err")"
[ "$(grep -c "started" "$work/adopt3.err")" = 2 ] || fail "expected the check and the new point to run: $(cat "$work/adopt3.err")"
grep -q "started omega: drum.omega_rpm = 60" "$work/adopt3.err" || fail "the new set's point did not run: $(cat "$work/adopt3.err")"
grep -q "2 sets: 6 runs and beds, each once, in one pool" "$work/adopt3.err" || fail "the two sets' runs were not pooled: $(cat "$work/adopt3.err")"
python3 - "$work/adopt3/fresh/values.json" <<'PY' || fail "the new set's values.json does not record the adoption"
import json, sys
v = json.load(open(sys.argv[1]))
assert any("--adopt-revision" in w and "identical" in w for w in v["warnings"]), v["warnings"]
PY
echo "ok: a campaign under --adopt-revision verifies once and covers a set with no cached point"

# ---- 3c. Later sessions of that campaign compare the point they checked before again, even
# once a cheaper point is in the cache (re-running a new cheapest point every session would
# cost a check each time for nothing). Session 2 runs the set with a point added (60 rpm,
# 2.5 mm) that is cheaper than the checked one, in the same set; session 3 finds it cached.
variant "$work/fresher.json" 'd["sweeps"].append({"name": "fast", "vary": {"drum.omega_rpm": [60]}, "set": {"grains.diameter_m": 0.0025}})'
for session in 2 3; do
  "$repose" figures "$work/fresher.json" "$work/fresh.json" --out "$work/adopt3" --cache "$work/adopt3_cache" \
    --adopt-revision "$own" --dry-run >"$work/campaign${session}_dry.txt" 2>&1 \
    || fail "session $session's dry run exited $?: $(cat "$work/campaign${session}_dry.txt")"
  grep -q "a session first compares this build's re-run of size: grains.diameter_m = 0.0025 of $work/fresher.json" \
    "$work/campaign${session}_dry.txt" || fail "session $session's dry run does not name the point checked before: $(grep -i adopt "$work/campaign${session}_dry.txt")"
  "$repose" figures "$work/fresher.json" "$work/fresh.json" --out "$work/adopt3" --cache "$work/adopt3_cache" \
    --adopt-revision "$own" 2>"$work/campaign${session}.err" || fail "session $session exited $?: $(tail -4 "$work/campaign${session}.err")"
  grep -q "identical to the run of revision $own" "$work/campaign${session}.err" || fail "session $session did not verify: $(cat "$work/campaign${session}.err")"
done
[ "$(grep -c "started" "$work/campaign2.err")" = 1 ] && grep -q "started fast: drum.omega_rpm = 60" "$work/campaign2.err" \
  || fail "session 2 should run only the new point: $(grep started "$work/campaign2.err")"
python3 - "$work/adopt3_cache" <<'PY' || fail "the test needs the new point to be the cheapest cached one"
import json, pathlib, sys
cost = {}
for r in pathlib.Path(sys.argv[1], "points").glob("*/result.json"):
    j = json.load(open(r))
    cost[j["scene"]["drum"]["omega_rpm"], j["scene"]["grains"]["diameter_m"]] = j["derived"]["particles"] * j["observed"]["steps"]
assert min(cost, key=cost.get) == (60.0, 0.0025), cost
PY
if grep -q "started" "$work/campaign3.err"; then fail "session 3 re-ran a point: $(grep started "$work/campaign3.err")"; fi
grep -q "compared this build's earlier re-run of size: grains.diameter_m = 0.0025" "$work/campaign3.err" \
  || fail "session 3 does not say it compared its earlier re-run: $(grep -i adopt "$work/campaign3.err")"
echo "ok: a campaign's later sessions compare the point they checked before instead of re-running a new cheapest one"

# ---- 4. Stopped sessions resume. A longer single point (~25 s) is stopped a few seconds in.
variant "$work/long.json" 'd["sweeps"] = [{"name": "omega", "vary": {"drum.omega_rpm": [40]}}]; d["scene"]["phases"]["measure_rev"] = 2.5; d["figures"] = [{"kind": "profiles"}]'
stop_and_resume() {  # $1 = signal, $2 = out dir
  local out=$2
  "$repose" figures "$work/long.json" --out "$out" 2>"$out.err" &
  local pid=$!
  for _ in $(seq 100); do grep -q "started omega" "$out.err" 2>/dev/null && break; sleep 0.2; done
  sleep 4
  kill -"$1" "$pid"
  local rc=0
  wait "$pid" || rc=$?
  # The run itself gets SIGTERM from the figure process, or from the kernel when that dies.
  for _ in $(seq 100); do pgrep -f "$out/cache" >/dev/null || break; sleep 0.2; done
  [ -f "$out/report.html" ] && fail "$1: a stopped session left a report"
  ls "$out"/cache/points/*/checkpoint/state.ckpt >/dev/null 2>&1 || fail "$1: no checkpoint after the stop: $(cat "$out.err")"
  # --dry-run says how far the stopped run is.
  "$repose" figures "$work/long.json" --out "$out" --dry-run | grep -Eq "checkpoint: (transient|measure) [0-9]+ % \(" \
    || fail "$1: --dry-run does not say how far the checkpointed run is"
  "$repose" figures "$work/long.json" --out "$out" 2>"$out.err2" || fail "$1: the resumed session exited $?: $(cat "$out.err2")"
  grep -q "resuming omega" "$out.err2" || fail "$1: the point did not resume: $(cat "$out.err2")"
  python3 -c "import json, glob, sys; r = json.load(open(glob.glob(sys.argv[1] + '/cache/points/*/result.json')[0])); assert r['cost']['resumed']" "$out" \
    || fail "$1: result not from a resumed run"
  [ -s "$out/report.html" ] || fail "$1: no report after resuming"
  echo "$rc"
}
rc=$(stop_and_resume TERM "$work/t")
[ "$rc" = 143 ] || fail "SIGTERM: exit status $rc, expected 143"
grep -q "continue with the same command" "$work/t.err" || fail "SIGTERM: no resume hint: $(cat "$work/t.err")"
echo "ok: SIGTERM, then resume"
stop_and_resume KILL "$work/k" >/dev/null
same_values "$work/t/values.json" "$work/k/values.json" || fail "SIGTERM- and SIGKILL-interrupted sessions disagree"
echo "ok: SIGKILL, then resume (same values as after SIGTERM)"

# ---- 4a. A campaign stopped while a later set's run is on: the sets whose runs are all
# done still get their reports; the stopped set gets none, and the same command finishes it.
cp -r "$work/a/cache" "$work/camp_cache"
"$repose" figures "$tiny" "$work/long.json" --out "$work/camp" --cache "$work/camp_cache" 2>"$work/camp.err" &
pid=$!
for _ in $(seq 100); do grep -q "started omega" "$work/camp.err" 2>/dev/null && break; sleep 0.2; done
sleep 3
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" = 143 ] || fail "stopped campaign: exit status $rc, expected 143: $(cat "$work/camp.err")"
[ -s "$work/camp/tiny/report.html" ] || fail "the finished set has no report after the stop: $(cat "$work/camp.err")"
[ -e "$work/camp/long/report.html" ] && fail "the stopped set left a report"
# --so-far draws each set from what is finished, into OUT/<set>/so_far, running nothing: the
# stopped point is listed with how far it is, and the report says it is partial.
cp "$work/camp/tiny/values.json" "$work/camp/tiny_before_so_far.json"
ckpt=$(ls "$work"/camp_cache/points/*/checkpoint/state.ckpt | head -1)
ckpt_sum=$(md5sum < "$ckpt")
"$repose" figures "$tiny" "$work/long.json" --out "$work/camp" --cache "$work/camp_cache" --so-far 2>"$work/sofar.err" \
  || fail "--so-far exited $?: $(cat "$work/sofar.err")"
[ "$(md5sum < "$ckpt")" = "$ckpt_sum" ] || fail "--so-far touched the stopped run's checkpoint"
[ -e "$work/camp/long/report.html" ] && fail "--so-far wrote the stopped set's complete report"
grep -q "not finished: checkpoint: \(transient\|measure\) [0-9]* %" "$work/camp/long/so_far/report.md" \
  || fail "--so-far does not say how far the stopped point is: $(cat "$work/camp/long/so_far/report.md")"
grep -q "(so far)" "$work/camp/long/so_far/report.md" || fail "--so-far's report does not say it is partial"
python3 -c "import json, sys; c = json.load(open(sys.argv[1])); assert [s['report'] for s in c['sets']] == ['complete', 'so far'] and c['sets'][1]['pending'] == 1, c" \
  "$work/camp/campaign.json" || fail "the summary does not tell the finished set from the one so far"
python3 - "$work/camp" <<'PY' || fail "--so-far's values.json"
import json, sys
long = json.load(open(sys.argv[1] + "/long/so_far/values.json"))
assert long["partial"] is True and long["points_pending"] == 1, (long["partial"], long["points_pending"])
assert long["points"][0]["pending"].startswith("checkpoint:"), long["points"][0]
# a set whose runs are all done gets its complete report, with the same numbers
import os
assert not os.path.exists(sys.argv[1] + "/tiny/so_far")
full = json.load(open(sys.argv[1] + "/tiny/values.json"))
assert full["partial"] is False and full["points_pending"] == 0
before = json.load(open(sys.argv[1] + "/tiny_before_so_far.json"))
assert [p.get("theta_endcap_deg") for p in before["points"]] == [p.get("theta_endcap_deg") for p in full["points"]]
assert [(f["series"], f["fits"]) for f in before["figures"]] == [(f["series"], f["fits"]) for f in full["figures"]]
PY
"$repose" figures "$tiny" "$work/long.json" --out "$work/camp" --cache "$work/camp_cache" 2>"$work/camp2.err" \
  || fail "the resumed campaign exited $?: $(cat "$work/camp2.err")"
[ -s "$work/camp/long/report.html" ] || fail "no report for the resumed set"
[ -e "$work/camp/long/so_far" ] && fail "the complete report left the --so-far one beside it"
python3 -c "import json, sys; c = json.load(open(sys.argv[1])); assert [s['report'] for s in c['sets']] == ['complete', 'complete'], c" \
  "$work/camp/campaign.json" || fail "the finished campaign's summary does not say both sets are complete"
echo "ok: a stopped campaign keeps the reports of its finished sets; --so-far draws what is finished, running nothing"

# ---- 5. Two MPI ranks: the same values.json as one process.
if command -v mpirun >/dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  mpirun -np 2 "$repose" figures "$tiny" --out "$work/m" 2>"$work/m.err" || fail "mpirun -np 2 exited $?: $(cat "$work/m.err")"
  grep -q "\[rank 1\]" "$work/m.err" || fail "rank 1 ran nothing: $(cat "$work/m.err")"
  same_values "$work/a_values.json" "$work/m/values.json" || fail "2 ranks and 1 process disagree"
  python3 -c "import json, sys; assert json.load(open(sys.argv[1]))['cost']['ranks'] == 2" "$work/m/values.json" || fail "ranks not recorded"
  # A bed's rank sees none of its points: a bed not needed (2e) is not settled over ranks either.
  for b in $(python3 -c "import json, sys; print(' '.join(b['key'] for b in json.load(open(sys.argv[1]))['cost']['beds']))" "$work/m/values.json"); do
    rm -rf "$work/m/cache/beds/$b"
  done
  mpirun -np 2 "$repose" figures "$tiny" --out "$work/m" 2>"$work/m2.err" || fail "mpirun -np 2 without the beds exited $?: $(cat "$work/m2.err")"
  if grep -q "started" "$work/m2.err"; then fail "ranks settled beds whose points are done: $(cat "$work/m2.err")"; fi
  same_values "$work/a_values.json" "$work/m/values.json" || fail "2 ranks without the beds give other values"
  echo "ok: 2 MPI ranks = 1 process"
else
  fail "mpirun not found (scripts/setup.sh installs OpenMPI)"
fi

# ---- 6. Bad sets fail before anything runs, naming the key.
bad() {  # $1 = Python edit, $2 = text the message must hold
  variant "$work/bad.json" "$1"
  local rc=0
  "$repose" figures "$work/bad.json" --out "$work/bad" 2>"$work/bad.err" || rc=$?
  [ "$rc" = 2 ] || fail "bad set ($1): exit $rc, expected 2"
  grep -qF -- "$2" "$work/bad.err" || fail "bad set ($1): message lacks '$2': $(cat "$work/bad.err")"
  [ -e "$work/bad" ] && fail "bad set ($1): output written"
  return 0
}
bad 'd["sweeps"][0]["vary"] = {"drum.omega_rmp": [10]}' 'drum.omega_rmp: unknown key (did you mean "omega_rpm"?)'
bad 'd["sweeps"][0]["vary"]["drum.omega_rpm"] = []' 'expected a non-empty list of values'
bad 'd["sweeps"][0]["vary"] = {}' 'sweeps[0].vary'
bad 'd["scene"]["drum"]["axial_boundary"] = "periodic"; d["figures"].append({"kind": "zeta_r_vs_d_r"})' 'needs zeta from the end-cap profile'
bad 'd["scene"]["analysis"] = {"enabled": False}' 'needs the angle meter'
bad 'd["figures"][0]["sweep"] = "omegaa"' 'figures[0].sweep = "omegaa"'
bad 'd["figures"][0]["kind"] = "theta_omegaa"' 'figures[0].kind = "theta_omegaa"'
bad 'd["sweeps"][1]["vary"] = {"time.dt_s": [1e-3]}' 'stability bound'
bad 'd["figures"][2]["at"] = {"drum.omega_rpm": 31}' 'no point matches'
bad 'd["sweeps"][1]["name"] = "omega"' 'expected a name no other sweep has'
echo "ok: bad sets"
