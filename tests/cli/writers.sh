#!/usr/bin/env bash
# One writer per run directory, and checkpoints that prove whose they are: a second `repose
# run` into a directory being written, and a second resume of one run, are refused at once
# (exit 2) naming the holder, or wait with --wait; a checkpoint copied from another run's
# directory is refused (exit 2) and the directory's own snapshots are kept.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'pkill -f "$work" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
scene=$root/tests/calibration/tiny_scene.json
short=(--set phases.transient_rev=0.02 --set phases.settle_max_s=0.05 --set output.snapshots=true
       --set output.snapshot_interval_s=0.002)
long=(--set phases.measure_rev=100 --checkpoint-every-steps 200)

wait_for() {  # file pid: until the file exists (the writer still running)
  for _ in $(seq 1 600); do
    [ -s "$1" ] && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.02
  done
  return 1
}
# A run stopped by SIGINT once it has published a few snapshots and a checkpoint after them.
interrupted() {  # dir seed
  "$repose" run "$scene" "${short[@]}" "${long[@]}" --set seed="$2" --out "$1" -q &
  local pid=$!
  wait_for "$1/snapshots/snapshot_00003.vtp" $pid || fail "$1: no snapshots appeared"
  sleep 0.3
  kill -INT $pid; wait $pid || true
  [ -f "$1/checkpoint/state.ckpt" ] || fail "$1: no checkpoint"
}

# ---- Two writers: the second is refused at once, naming the first.
"$repose" run "$scene" "${short[@]}" "${long[@]}" --out "$work/d" -q &
first=$!
wait_for "$work/d/.repose-run.lock" $first || fail "the first run took no lock"
rc=0; "$repose" run "$scene" "${short[@]}" --set seed=7 --out "$work/d" -q --force 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "a second writer: exit $rc, expected 2 ($(cat "$work/err"))"
grep -q "is being written by another repose process: pid $first on host .* (repose run)" "$work/err" \
  || fail "the refusal does not name the holder: $(cat "$work/err")"
kill -INT $first; wait $first || true
[ -f "$work/d/checkpoint/state.ckpt" ] || fail "the first run left no checkpoint"
[ ! -e "$work/d/result.json" ] || fail "the refused writer wrote a result"
echo "ok: a second writer is refused, naming the holder"

# ---- Two resumes of one run: the second is refused; with --wait it waits for the first.
"$repose" run --resume "$work/d" -q &
resumer=$!
wait_for "$work/d/.repose-run.lock" $resumer || fail "the resume took no lock"
rc=0; "$repose" run --resume "$work/d" -q 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "a second resume: exit $rc, expected 2 ($(cat "$work/err"))"
grep -q "pid $resumer .*(repose run --resume)" "$work/err" || fail "the second resume does not name the first: $(cat "$work/err")"
"$repose" run --resume "$work/d" --wait 2>"$work/wait.err" &
waiter=$!
sleep 0.5
kill -0 $waiter 2>/dev/null || fail "--wait did not wait: $(cat "$work/wait.err")"
if grep -q "resuming at step" "$work/wait.err"; then fail "--wait resumed beside the first resume"; fi
kill -INT $resumer; wait $resumer || true
for _ in $(seq 1 300); do grep -q "resuming at step" "$work/wait.err" && break; sleep 0.02; done
grep -q "resuming at step" "$work/wait.err" || fail "--wait did not resume once the first stopped: $(cat "$work/wait.err")"
kill -INT $waiter; wait $waiter || true
[ -f "$work/d/checkpoint/state.ckpt" ] || fail "no checkpoint after the waiting resume"
echo "ok: a second resume is refused, or waits with --wait"

# ---- A checkpoint of another run is refused, and nothing of this run is deleted.
interrupted "$work/a" 1
interrupted "$work/b" 2
nb=$(ls "$work/b/snapshots" | wc -l)
cp "$work/b/checkpoint/state.ckpt" "$work/b.ckpt"
cp "$work/a/checkpoint/state.ckpt" "$work/b/checkpoint/state.ckpt"
rc=0; "$repose" run --resume "$work/b" -q 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "a swapped checkpoint: exit $rc, expected 2 ($(cat "$work/err"))"
grep -q "checkpoint/state.ckpt is of another run (run id [0-9a-f]*; this directory's manifest records run [0-9a-f]*): it was copied here from another run directory" "$work/err" \
  || fail "the refusal does not say whose the checkpoint is: $(cat "$work/err")"
[ "$(ls "$work/b/snapshots" | wc -l)" = "$nb" ] || fail "the refused resume deleted snapshots"
[ ! -e "$work/b/result.json" ] || fail "the refused resume wrote a result"
# The other way round (b's into a, whose snapshots are fewer or more): refused the same way.
cp "$work/b.ckpt" "$work/a/checkpoint/state.ckpt"
rc=0; "$repose" run --resume "$work/a" -q 2>"$work/err" || rc=$?
[ $rc = 2 ] && grep -q "is of another run" "$work/err" || fail "b's checkpoint in a: exit $rc: $(cat "$work/err")"
# Its own checkpoint back: it resumes and finishes.
cp "$work/b.ckpt" "$work/b/checkpoint/state.ckpt"
"$repose" run --resume "$work/b" -q --measure-rev 0.05 2>"$work/err" || fail "b's own checkpoint: $(cat "$work/err")"
[ -f "$work/b/result.json" ] || fail "b did not finish"
echo "ok: a checkpoint copied from another run is refused, naming whose it is"
echo "writers: all checks passed"
