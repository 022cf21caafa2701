#!/usr/bin/env bash
# `repose run --out DIR` never deletes what it did not write: a directory with foreign files
# is refused (and --force leaves those files alone), an interrupted run is not discarded by a
# fresh start, links out of the directory are not followed, and a rerun of the same scene
# says what it removes.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
scene=$root/tests/calibration/tiny_scene.json
short=(--set phases.transient_rev=0.02 --set phases.measure_rev=0.05 --set phases.settle_max_s=0.05 --set output.snapshots=true)
run() { "$repose" run "$scene" "${short[@]}" "$@"; }

# ---- A folder of the user's: refused, untouched; --force runs beside the files and keeps them.
mkdir -p "$work/mine/snapshots" "$work/mine/checkpoint_notes"
echo keep >"$work/mine/notes.txt"
echo keep >"$work/mine/snapshots/figure.vtp"
if run --out "$work/mine" -q 2>"$work/err"; then fail "ran in a folder of foreign files"; fi
grep -q "holds files repose did not write" "$work/err" || fail "no reason given: $(cat "$work/err")"
grep -q "notes.txt" "$work/err" || fail "the message does not name the files"
[ -f "$work/mine/notes.txt" ] && [ -f "$work/mine/snapshots/figure.vtp" ] || fail "a refused run deleted files"
run --out "$work/mine" -q --force || fail "--force did not run"
[ -f "$work/mine/notes.txt" ] && [ -f "$work/mine/snapshots/figure.vtp" ] && [ -d "$work/mine/checkpoint_notes" ] || fail "--force deleted the user's files"
[ -f "$work/mine/result.json" ] || fail "--force run wrote no result"

# ---- --out . in a working folder.
mkdir -p "$work/cwd" && echo data >"$work/cwd/data.csv"
if (cd "$work/cwd" && "$repose" run "$scene" "${short[@]}" --out . -q 2>"$work/err"); then fail "--out . ran in a working folder"; fi
[ -f "$work/cwd/data.csv" ] || fail "--out . deleted data.csv"

# ---- An interrupted run is not discarded by a fresh start.
interrupted() {  # dir: a run stopped by SIGINT once its first checkpoint exists
  "$repose" run "$scene" "${short[@]}" --out "$1" -q --set phases.measure_rev=100 --checkpoint-every-steps 200 &
  local pid=$!
  for _ in $(seq 1 400); do [ -f "$1/checkpoint/state.ckpt" ] && break; sleep 0.05; done
  kill -INT $pid; wait $pid || true
  [ -f "$1/checkpoint/state.ckpt" ] || fail "no checkpoint to test with"
}
interrupted "$work/cut"
if run --out "$work/cut" -q 2>"$work/err"; then fail "a fresh start discarded an interrupted run"; fi
grep -q -- "--resume" "$work/err" || fail "the message does not say --resume: $(cat "$work/err")"
[ -f "$work/cut/checkpoint/state.ckpt" ] || fail "the checkpoint was deleted"
run --out "$work/cut" --force 2>"$work/err" || fail "--force over a checkpoint"
grep -q "removed .* file(s) of an earlier run" "$work/err" || fail "--force did not say what it removed: $(cat "$work/err")"
# A file named like a checkpoint that repose did not write is neither resumed nor replaced.
mkdir -p "$work/standin/checkpoint"
echo "stand-in" >"$work/standin/checkpoint/state.ckpt"
if run --out "$work/standin" -q --force 2>"$work/err"; then fail "--force replaced a checkpoint repose did not write"; fi
grep -q "checkpoint/state.ckpt lies where a run writes" "$work/err" || fail "stand-in: $(cat "$work/err")"
[ "$(cat "$work/standin/checkpoint/state.ckpt")" = stand-in ] || fail "the stand-in was touched"

# ---- Ownership is by record, not by name: a user's files named like repose's are kept.
mkdir -p "$work/named/checkpoint" "$work/named/renders"
echo model >"$work/named/checkpoint/model.pt"
echo photo >"$work/named/renders/photo.png"
echo thesis >"$work/named/thesis.tmp.docx"
rc=0; run --out "$work/named" -q 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "a folder of files named like repose's: exit $rc, expected 2 ($(cat "$work/err"))"
for f in checkpoint/model.pt renders/photo.png thesis.tmp.docx; do
  grep -q "$f" "$work/err" || fail "the refusal does not name $f: $(cat "$work/err")"
  [ -f "$work/named/$f" ] || fail "$f was deleted"
done
# With --force: the files in the way of a run are named and kept, the run refused.
rc=0; run --out "$work/named" -q --force 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "--force beside files in the way: exit $rc"
grep -q "checkpoint/model.pt, renders/photo.png lie where a run writes" "$work/err" || fail "--force: $(cat "$work/err")"
rm "$work/named/checkpoint/model.pt" "$work/named/renders/photo.png"
run --out "$work/named" -q --force || fail "--force beside a file out of the way"
[ -f "$work/named/thesis.tmp.docx" ] || fail "--force deleted thesis.tmp.docx"
[ -f "$work/named/result.json" ] || fail "--force: no result"

# ---- A file of repose's changed since it was written is no longer repose's: it is kept.
run --out "$work/edited" -q || fail "edited: first run"
echo "# my notes" >>"$work/edited/theta_profile.csv"
rc=0; run --out "$work/edited" -q 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "edited: exit $rc, expected 2"
grep -q "changed since repose wrote them (theta_profile.csv)" "$work/err" || fail "edited: $(cat "$work/err")"
grep -q "my notes" "$work/edited/theta_profile.csv" || fail "edited: the edit was lost"

# ---- Links out of the run directory are not followed.
mkdir -p "$work/elsewhere" "$work/linked"
echo keep >"$work/elsewhere/snapshot_00000.vtp"
ln -s "$work/elsewhere" "$work/linked/snapshots"
if run --out "$work/linked" -q --force 2>"$work/err"; then fail "wrote through a linked snapshots/"; fi
grep -q "symbolic link" "$work/err" || fail "no word on the link: $(cat "$work/err")"
[ "$(cat "$work/elsewhere/snapshot_00000.vtp")" = keep ] || fail "a file behind the link was touched"

# ---- The same scene again in its own folder: allowed, and it says what it removes.
run --out "$work/again" -q || fail "first run"
n=$(ls "$work/again/snapshots" | wc -l)
run --out "$work/again" 2>"$work/err" || fail "rerun of the same scene: $(cat "$work/err")"
grep -q "removed $((n + 1)) file(s) of an earlier run" "$work/err" || fail "rerun: $(grep removed "$work/err") (expected $n snapshots and result.json)"
echo "out_dir: all checks passed"
