#!/usr/bin/env bash
# A damaged or edited checkpoint is refused by `repose run --resume`, with a reason and exit 2,
# and the checkpoint is left as it was: bit flips anywhere (the CRC-32), and states that carry
# a valid checksum but cannot be a run's (a clock that is NaN or disagrees with the step
# count, a snapshot scheduled at -1e300 s, a duplicated grain id, a phase of 1e12 steps,
# neighbour-list offsets that point past the list), and a checkpoint rewritten by another
# program (the directory's manifest records the bytes repose wrote). A resume on a finished run
# says so.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
scene="$root/tests/calibration/tiny_scene.json"
short=(--set phases.settle_max_s=0.05 --set phases.transient_rev=0.02 --set phases.measure_rev=0.3
       --set time.steps_per_contact=10)

# A checkpoint in the measure phase, by SIGINT.
d="$work/run"
"$repose" run "$scene" --out "$d" --quiet "${short[@]}" --checkpoint-every-steps 300 2>"$d.err" &
pid=$!
for _ in $(seq 1 1200); do
  [ -f "$d/checkpoint/state.ckpt" ] && head -c 100000 "$d/checkpoint/state.ckpt" | grep -aqF '"phase":2' && break
  kill -0 $pid 2>/dev/null || fail "the run ended before a measure-phase checkpoint: $(cat "$d.err")"
  sleep 0.05
done
kill -INT $pid
wait $pid && fail "SIGINT: expected exit 130" || true
cp "$d/checkpoint/state.ckpt" "$work/good.ckpt"

tried=0
refused() {  # name expected-text: the edited checkpoint in $d is refused, exit 2, and left alone
  tried=$((tried + 1))
  local before rc=0
  before=$(sha256sum "$d/checkpoint/state.ckpt")
  "$repose" run --resume "$d" --quiet >"$work/$1.out" 2>"$work/$1.err" || rc=$?
  [ "$rc" = 2 ] || fail "$1: exit $rc, expected 2: $(head -c 400 "$work/$1.err")"
  grep -qF -- "$2" "$work/$1.err" || fail "$1: the message does not say \"$2\": $(head -c 400 "$work/$1.err")"
  [ "$(sha256sum "$d/checkpoint/state.ckpt")" = "$before" ] || fail "$1: the refused checkpoint was changed"
  [ ! -e "$d/result.json" ] || fail "$1: a result.json was written"
  echo "ok: $1 refused ($(grep -o 'checkpoint[^;]*' "$work/$1.err" | head -1 | cut -c1-110))"
}

# Bit flips at 8 places through the body: every one is caught by the checksum.
size=$(stat -c %s "$work/good.ckpt")
for k in 1 2 3 4 5 6 7 8; do
  python3 - "$work/good.ckpt" "$d/checkpoint/state.ckpt" "$k" <<'PY'
import sys
data = bytearray(open(sys.argv[1], "rb").read())
k = int(sys.argv[3])
at = len(data) * k // 9
data[at] ^= 1 << (k % 8)
open(sys.argv[2], "wb").write(data)
PY
  refused "flip_$k" "damaged"
done

# Edits that keep a valid checksum: the reader's range checks must catch them.
edit() {  # what: rewrite $d's checkpoint from good.ckpt with one field changed, checksum recomputed
  python3 - "$work/good.ckpt" "$d/checkpoint/state.ckpt" "$1" <<'PY'
import json, struct, sys, zlib
data = open(sys.argv[1], "rb").read()
what = sys.argv[3]
assert data[:8] == b"REPOSECK" and struct.unpack_from("<I", data, 8)[0] == 2
hsize = struct.unpack_from("<Q", data, 12)[0]
header = json.loads(data[20:20 + hsize])
body = bytearray(data[20 + hsize:-4])
if what == "next_snapshot":
    header["cursor"]["next_snapshot_s"] = -1e300
elif what == "phase_step":
    header["cursor"]["phase_step"] = 10**12
h = json.dumps(header).encode()
scalars = 6 * 8 + 2 * 8
if what == "time_nan":
    struct.pack_into("<d", body, 0, float("nan"))
elif what == "time_shift":
    struct.pack_into("<d", body, 0, struct.unpack_from("<d", body, 0)[0] * 1.5 + 0.01)
# Arrays after the scalars: position, velocity, force (24 bytes each), radius, inv_mass (8), id (4).
at = scalars
arrays = {}
for name, width in (("position", 24), ("velocity", 24), ("force", 24), ("radius", 8), ("inv_mass", 8), ("id", 4),
                    ("spring0", 24), ("spring1", 24), ("list_start", 4), ("list_partner", 4)):
    n = struct.unpack_from("<Q", body, at)[0]
    arrays[name] = (at + 8, n)
    at += 8 + n * width
assert at == len(body)
if what == "duplicate_id":
    off, n = arrays["id"]
    struct.pack_into("<I", body, off + 4, struct.unpack_from("<I", body, off)[0])
elif what == "list_offsets":
    off, n = arrays["list_start"]
    struct.pack_into("<I", body, off + 4 * (n // 2), 0xFFFFFF)
elif what == "outside":
    off, n = arrays["position"]
    struct.pack_into("<d", body, off, 5.0)
elif what == "mass":
    off, n = arrays["inv_mass"]
    struct.pack_into("<d", body, off, struct.unpack_from("<d", body, off)[0] * 1.01)
out = data[:12] + struct.pack("<Q", len(h)) + h + bytes(body)
open(sys.argv[2], "wb").write(out + struct.pack("<I", zlib.crc32(out)))
PY
}
edit time_nan;      refused time_nan "time_s"
edit time_shift;    refused time_shift "does not fit its"
edit next_snapshot; refused next_snapshot "cursor"
edit phase_step;    refused phase_step "steps in a phase"
edit duplicate_id;  refused duplicate_id "appears twice"
edit list_offsets;  refused list_offsets "neighbour list"
edit outside;       refused outside "outside the drum"
edit mass;          refused mass "radius or mass"

# Rewritten by the editor with nothing changed but its header's spacing: a valid checkpoint,
# but not the bytes repose wrote there, so the directory's manifest refuses it.
edit none;          refused rewritten "not the checkpoint repose wrote here"

# The good file itself resumes and finishes; with another --threads than the run had, it says
# so and result.json records both counts.
cp "$work/good.ckpt" "$d/checkpoint/state.ckpt"
"$repose" run --resume "$d" --threads 2 2>"$work/resume.err" || fail "the intact checkpoint did not resume: $(head -c 400 "$work/resume.err")"
[ -f "$d/result.json" ] || fail "no result.json after the resume"
grep -q "resuming with --threads 2 where the run had 1" "$work/resume.err" || fail "no word of the thread change: $(head -c 600 "$work/resume.err")"
python3 - "$d/result.json" <<'PY' || fail "cost.threads_history"
import json, sys
h = json.load(open(sys.argv[1]))["cost"]["threads_history"]
assert [e["threads"] for e in h] == [1, 2] and h[0]["from_step"] == 0 and h[1]["from_step"] > 0, h
PY
echo "ok: the intact checkpoint resumes (with --threads 2: said, and recorded in cost.threads_history)"

# --resume on the finished run: the run is complete, exit 2.
rc=0
"$repose" run --resume "$d" --quiet 2>"$work/done.err" || rc=$?
[ "$rc" = 2 ] && grep -qF "complete" "$work/done.err" || fail "--resume on a finished run: exit $rc: $(cat "$work/done.err")"
echo "ok: --resume on a finished run says it is complete"
echo "ok: $tried damaged or edited checkpoints refused, of a checkpoint of $size bytes"
