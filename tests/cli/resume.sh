#!/usr/bin/env bash
# Checkpoints and resume: a run stopped by SIGINT, and one killed by SIGKILL, then resumed
# with `repose run --resume DIR`, give byte-identical snapshots and the same result.json
# (apart from the "cost" object) as the same run uninterrupted.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
scene="$root/configs/examples/quickstart.json"
# t_c/10 (the fast preset's step) halves the cost; a resume is exact at any step.
short=(--set phases.settle_max_s=0.2 --set phases.transient_rev=0.02 --set phases.measure_rev=0.08
       --set output.snapshot_interval_s=0.02 --set time.steps_per_contact=10)

"$repose" run "$scene" --out "$work/whole" --quiet "${short[@]}" || fail "uninterrupted run"
[ ! -e "$work/whole/checkpoint" ] || fail "a finished run kept its checkpoint"

same_run() {  # dir: compare with the uninterrupted run
  local d=$1
  [ -f "$d/result.json" ] || fail "$d: no result.json after resume"
  [ ! -e "$d/checkpoint" ] || fail "$d: the finished run kept its checkpoint"
  local a b
  a=$(ls "$work/whole/snapshots" | wc -l); b=$(ls "$d/snapshots" | wc -l)
  [ "$a" = "$b" ] || fail "$d: $b snapshots, uninterrupted $a"
  for f in "$work/whole"/snapshots/*.vtp; do
    cmp -s "$f" "$d/snapshots/$(basename "$f")" || fail "$d: $(basename "$f") differs from the uninterrupted run"
  done
  cmp -s "$work/whole/settled_bed.vtp" "$d/settled_bed.vtp" || fail "$d: settled_bed.vtp differs"
  cmp -s "$work/whole/theta_profile.csv" "$d/theta_profile.csv" || fail "$d: theta_profile.csv differs"
  python3 - "$work/whole/result.json" "$d/result.json" <<'PY' || fail "$d: result.json differs outside cost"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["cost"]["resumed"] is True
for r in (a, b):
    for k in ("cost", "run_id", "checksum"): del r[k]  # what differs from run to run
    for x in r["outputs"].get("renders", []):
        x.pop("render_seconds", None)
assert a == b, [k for k in a if a[k] != b.get(k)]
PY
  cmp -s "$work/whole/renders/profile.png" "$d/renders/profile.png" || fail "$d: the replayed profile image differs"
}

wait_for_checkpoint() {  # dir pid [phase]: until a checkpoint (of that phase: 0 settle, 2 measure) exists
  wait_for_checkpoint_with "$1" "$2" "${3:+\"phase\":$3}"
}
wait_for_checkpoint_with() {  # dir pid [text]: until a checkpoint (whose header holds that text) exists
  for _ in $(seq 1 1200); do
    if [ -f "$1/checkpoint/state.ckpt" ]; then
      [ -z "${3:-}" ] && return 0
      head -c 100000 "$1/checkpoint/state.ckpt" | grep -aqF "$3" && return 0
    fi
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

interrupt_and_resume() {  # name phase delay: SIGINT once a checkpoint of that phase exists
  local d="$work/$1"
  "$repose" run "$scene" --out "$d" --quiet "${short[@]}" --checkpoint-every-steps 2000 2>"$d.err" &
  local pid=$!
  wait_for_checkpoint "$d" $pid "$2" || fail "$1: no checkpoint of phase $2 appeared"
  sleep "$3"
  kill -INT $pid
  local rc=0; wait $pid || rc=$?
  [ $rc = 130 ] || fail "$1: SIGINT gave exit code $rc, expected 130 ($(cat "$d.err"))"
  grep -q "continue with: repose run --resume" "$d.err" || fail "$1: SIGINT message: $(cat "$d.err")"
  [ ! -e "$d/result.json" ] || fail "$1: an interrupted run left a result.json"
  "$repose" run --resume "$d" --quiet || fail "$1: resume after SIGINT"
  same_run "$d"
  echo "ok: SIGINT $(grep -o 'at step [0-9]* (t = [^)]*, [a-z]* phase' "$d.err"), resumed: identical"
}

# SIGINT: the run finishes its step, writes a checkpoint, says how to continue, exits 130;
# once while settling, once while measuring (snapshots and renders replayed on resume).
interrupt_and_resume int_settle 0 0.3
interrupt_and_resume int_measure 2 0.3

# A resumed run's progress lines count the phase from its start, not from the resume.
d="$work/int_progress"
"$repose" run "$scene" --out "$d" --quiet "${short[@]}" --checkpoint-every-steps 2000 2>"$d.err" &
pid=$!
wait_for_checkpoint "$d" $pid 2 || fail "progress: no checkpoint of the measure phase appeared"
sleep 0.5  # a short wait: the measurement must have most of its length left for the resume to report
kill -INT $pid
wait $pid || true
python3 - "$d/checkpoint/state.ckpt" > "$d.done" <<'PY' || fail "progress: checkpoint header"
import json, sys
raw = open(sys.argv[1], "rb").read(1 << 20)
h, _ = json.JSONDecoder().raw_decode(raw[raw.index(b"{"):].decode("latin-1"))
assert h["cursor"]["phase"] == 2
print(h["time_s"] - h["cursor"]["phase_start_s"])
PY
"$repose" run --resume "$d" --progress-every-minutes 0.00001 2>"$d.resume.err" || fail "progress: resume"
python3 - "$(cat "$d.done")" "$d.resume.err" <<'PY' || fail "progress after resume: $(grep '\[measure\]' "$d.resume.err" | head -2)"
import re, sys
done_at_stop = float(sys.argv[1])
lines = re.findall(r"\[measure\] ([0-9.e+-]+) / ([0-9.e+-]+) s simulated", open(sys.argv[2]).read())
assert lines and done_at_stop > 0.02, (lines, done_at_stop)
done, duration = float(lines[0][0]), float(lines[0][1])
assert done > done_at_stop, (done, done_at_stop)
assert abs(duration - 0.24) < 1e-9, duration
PY
echo "ok: progress after resume counts from the phase's start"

# SIGKILL: nothing runs at the end; the last periodic checkpoint is the one resumed.
"$repose" run "$scene" --out "$work/kill" --quiet "${short[@]}" --checkpoint-every-steps 3000 &
pid=$!
wait_for_checkpoint "$work/kill" $pid 2 || fail "no checkpoint of the measure phase appeared"
sleep 0.7
kill -KILL $pid
wait $pid 2>/dev/null || true
[ ! -e "$work/kill/result.json" ] || fail "a killed run left a result.json"
ls "$work/kill/checkpoint" | grep -q '\.tmp\.' && echo "note: a half-written temporary checkpoint was left (ignored)"
"$repose" run --resume "$work/kill" --quiet || fail "resume after SIGKILL"
same_run "$work/kill"
echo "ok: SIGKILL and resume"

# A run that keeps no snapshots (the study's reference run): the checkpoint carries the
# meters, nothing is kept to replay, `repose measure` reads the run in progress from the
# checkpoint, and the resumed run's result.json and analysis.windows equal an uninterrupted one's.
bare=(--set output.snapshots=false --set output.renders=[] --set output.settled_bed=false
      --set 'analysis.windows=[{"name": "first", "window_rev": 0.04}, {"name": "wide", "slice_width_m": 0.008}]')
"$repose" run "$scene" --out "$work/bare_whole" --quiet "${short[@]}" "${bare[@]}" || fail "bare: uninterrupted run"
[ -f "$work/bare_whole/windows/first.json" ] && [ -f "$work/bare_whole/windows/wide.json" ] || fail "bare: no windows written"
d="$work/bare"
"$repose" run "$scene" --out "$d" --quiet "${short[@]}" "${bare[@]}" --checkpoint-every-steps 2000 2>"$d.err" &
pid=$!
wait_for_checkpoint "$d" $pid 2 || fail "bare: no checkpoint of the measure phase appeared"
sleep 0.5
kill -INT $pid
wait $pid || true
[ -z "$(find "$d" -name '*.vtp')" ] || fail "bare: snapshots were kept: $(find "$d" -name '*.vtp' | head -3)"
"$repose" measure "$d" > "$d.progress.json" || fail "bare: repose measure on the run in progress"
python3 - "$d.progress.json" <<'PY' || fail "bare: repose measure on the checkpoint: $(head -c 300 "$d.progress.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["snapshots"] >= 1 and r["in_progress"]["step"] > 0 and "theta_profile" in r, r.keys()
PY
if "$repose" measure "$d" --window-rev 0.02 2>"$d.m.err"; then fail "bare: measured a window without snapshots"; fi
grep -q "keeps no snapshots" "$d.m.err" || fail "bare: message: $(cat "$d.m.err")"
"$repose" run --resume "$d" --quiet || fail "bare: resume"
python3 - "$work/bare_whole" "$d" <<'PY' || fail "bare: the resumed run differs"
import json, sys
a, b = sys.argv[1:]
ra, rb = (json.load(open(p + "/result.json")) for p in (a, b))
for r in (ra, rb):
    for k in ("cost", "run_id", "checksum"): del r[k]
assert ra == rb, [k for k in ra if ra[k] != rb.get(k)]
assert ra["outputs"]["windows"] == ["windows/first.json", "windows/wide.json"]
for w in ("first", "wide"):
    wa, wb = (json.load(open(p + "/windows/" + w + ".json")) for p in (a, b))
    assert wa == wb, w
PY
echo "ok: a run without snapshots resumes from the meters its checkpoint carries, windows included"

# An accuracy-driven run (phases.length "accuracy") stopped in its transient and in its
# measurement resumes to the same result: the rules decide from the meters the checkpoint
# carries, and result.json says why each phase ended.
acc=(--set phases.length=accuracy --set phases.transient_max_rev=0.2 --set phases.measure_max_rev=0.2
     --set analysis.target_error_deg=1.0 --set 'analysis.needs=["theta_middle"]')
"$repose" run "$scene" --out "$work/acc_whole" --quiet "${short[@]}" "${bare[@]}" "${acc[@]}" || fail "accuracy: uninterrupted run"
for phase in 1 2; do
  d="$work/acc_$phase"
  "$repose" run "$scene" --out "$d" --quiet "${short[@]}" "${bare[@]}" "${acc[@]}" --checkpoint-every-steps 1000 2>"$d.err" &
  pid=$!
  wait_for_checkpoint "$d" $pid $phase || fail "accuracy: no checkpoint of phase $phase appeared"
  kill -INT $pid
  wait $pid || true
  if "$repose" run --resume "$d" --measure-rev 0.1 2>"$d.amend.err"; then fail "accuracy: amended the floor of a driven run"; fi
  grep -q "phases.measure_max_rev" "$d.amend.err" || fail "accuracy: --measure-rev message: $(cat "$d.amend.err")"
  "$repose" run --resume "$d" --quiet || fail "accuracy: resume from phase $phase"
  python3 - "$work/acc_whole" "$d" <<'PY' || fail "accuracy: the run resumed from phase $phase differs"
import json, sys
ra, rb = (json.load(open(p + "/result.json")) for p in sys.argv[1:])
for r in (ra, rb):
    for k in ("cost", "run_id", "checksum"): del r[k]
assert ra == rb, [k for k in ra if ra[k] != rb.get(k)]
rl = ra["run_length"]
assert rl["mode"] == "accuracy" and [p["name"] for p in rl["phases"]] == ["transient", "measure"], rl
assert all(p["ended"] in ("stationary", "target", "ceiling") and p["why"] for p in rl["phases"]), rl
assert all(p["floor_rev"] * (1 - 1e-4) <= p["rev"] <= p["ceiling_rev"] * (1 + 1e-4) for p in rl["phases"]), rl  # to a step
PY
done
echo "ok: an accuracy-driven run resumes from its transient and its measurement to the same result"

# --measure-rev on resume: a run stopped while measuring ends after fewer revolutions than
# its scene said, along the same trajectory: its angles and windows equal those of a run of
# the amended scene from the start (a window that reached past the new end ends with it, one
# that would start after it is dropped), and result.json says what changed, resume by resume.
wins='[{"name": "first", "window_rev": 0.04}, {"name": "late", "skip_rev": 0.04, "window_rev": 0.04}, {"name": "last", "skip_rev": 0.07}]'
short_wins='[{"name": "first", "window_rev": 0.04}, {"name": "late", "skip_rev": 0.04, "window_rev": 0.02}]'
"$repose" run "$scene" --out "$work/amend_whole" --quiet "${short[@]}" "${bare[@]}" --set phases.measure_rev=0.06 \
  --set "analysis.windows=$short_wins" || fail "amend: uninterrupted run of the amended scene"
d="$work/amend"
"$repose" run "$scene" --out "$d" --quiet "${short[@]}" "${bare[@]}" --set "analysis.windows=$wins" \
  --checkpoint-every-steps 500 2>"$d.err" &
pid=$!
wait_for_checkpoint "$d" $pid 2 || fail "amend: no checkpoint of the measure phase appeared"
kill -INT $pid
wait $pid || true
if "$repose" run --resume "$d" --measure-rev 0.000001 2>"$d.small.err"; then fail "amend: ended the measurement before its checkpoint"; fi
grep -q -- "--measure-rev 1e-06: the run has measured .* revolutions already" "$d.small.err" || fail "amend: message: $(cat "$d.small.err")"
# Amended twice: first to 0.07 (stopped again at its first checkpoint), then to 0.06. Each
# resume prints only its own changes; result.json lists both resumes' in order.
"$repose" run --resume "$d" --measure-rev 0.07 --checkpoint-every-steps 500 2>"$d.first.err" &
pid=$!
wait_for_checkpoint_with "$d" $pid '"amendments"' || fail "amend: the first resume wrote no checkpoint: $(cat "$d.first.err")"
kill -INT $pid
wait $pid || true
grep -q "resumed with phases.measure_rev 0.08 -> 0.07" "$d.first.err" || fail "amend: first resume: $(cat "$d.first.err")"
"$repose" run --resume "$d" --measure-rev 0.06 2>"$d.resume.err" || fail "amend: resume with --measure-rev 0.06: $(cat "$d.resume.err")"
grep -q "window late: window_rev 0.03 -> 0.02" "$d.resume.err" || fail "amend: no note of the shortened window: $(cat "$d.resume.err")"
[ "$(grep -c "resumed with" "$d.resume.err")" = 2 ] || fail "amend: the second resume printed other than its own 2 changes: $(cat "$d.resume.err")"
python3 - "$work/amend_whole" "$d" <<'PY' || fail "amend: the amended resume differs from the amended scene's run"
import json, sys
a, b = sys.argv[1:]
ra, rb = (json.load(open(p + "/result.json")) for p in (a, b))
changes = rb["cost"]["amended_on_resume"]
expected = ["phases.measure_rev 0.08 -> 0.07", "window last dropped", "window late: window_rev 0.04 -> 0.03",
            "phases.measure_rev 0.07 -> 0.06", "window late: window_rev 0.03 -> 0.02"]
assert len(changes) == len(expected) and all(c.startswith(e) for c, e in zip(changes, expected)), changes
assert rb["scene"]["phases"]["measure_rev"] == 0.06
assert abs(rb["scene"]["analysis"]["windows"][1]["window_rev"] - 0.02) < 1e-12
assert ra["observed"] == rb["observed"], (ra["observed"], rb["observed"])
for r in (ra, rb):
    for k in ("cost", "scene", "scene_hash", "run_id", "checksum"): del r[k]
assert ra == rb, [k for k in ra if ra[k] != rb.get(k)]
assert rb["outputs"]["windows"] == ["windows/first.json", "windows/late.json"], rb["outputs"]
for w in ("first", "late"):
    wa, wb = (json.load(open(p + "/windows/" + w + ".json")) for p in (a, b))
    for r in (wa, wb):
        for k in ("scene", "scene_hash"): del r[k]
    assert wa == wb, (w, [k for k in wa if wa[k] != wb.get(k)])
PY
if "$repose" run "$scene" --out "$work/x" --measure-rev 1 2>"$work/err"; then fail "--measure-rev without --resume was taken"; fi
echo "ok: --measure-rev on resume ends the measurement early along the same trajectory"

# Resuming what cannot be resumed: a clear message.
if "$repose" run --resume "$work/whole" 2>"$work/err"; then fail "resumed a finished run"; fi
grep -q "the run there is complete" "$work/err" || fail "message: $(cat "$work/err")"
mkdir -p "$work/bad/checkpoint" && head -c 100 /dev/urandom > "$work/bad/checkpoint/state.ckpt"
if "$repose" run --resume "$work/bad" 2>"$work/err"; then fail "resumed garbage"; fi
grep -q "not a repose checkpoint\|cut short" "$work/err" || fail "message: $(cat "$work/err")"
echo "ok: bad resumes refused"
