#!/usr/bin/env bash
# The render and video commands as a user runs them, and rendering inside a run: files
# made, videos checked by frame count, duration and codec (ffprobe), bad input refused
# with a clear message, a non-zero exit and no file left behind.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
probe() {  # file -> "codec frames duration"
  ffprobe -v error -select_streams v:0 -count_frames \
    -show_entries stream=codec_name,nb_read_frames -show_entries format=duration -of csv=p=0 "$1" | tr '\n' ',' 
}

# A short run that renders as it goes: an end-cap video and the last profile.
run="$work/run"
"$repose" run "$root/configs/examples/quickstart.json" --out "$run" --quiet \
  --set phases.settle_max_s=0.05 --set phases.transient_rev=0.005 --set phases.measure_rev=0.02 \
  --set output.snapshot_interval_s=0.01 \
  --set 'output.renders=[{"view":"endcap","width_px":320,"height_px":180,"video":true,"fps":5},{"view":"profile","width_px":320,"height_px":180}]' \
  || fail "run with renders exited $?"
n=$(ls "$run"/snapshots/*.vtp | wc -l)
[ -f "$run/renders/endcap.png" ] || fail "no renders/endcap.png"
[ -f "$run/renders/profile.png" ] || fail "no renders/profile.png"
[ -f "$run/renders/endcap.mp4" ] || fail "no renders/endcap.mp4"
info=$(probe "$run/renders/endcap.mp4")
python3 - "$info" "$n" 5 <<'PY' || fail "streamed video: $info (snapshots $n)"
import sys
fields = [f for f in sys.argv[1].replace("\n", ",").split(",") if f]
codec, frames, duration = fields[0], int(fields[1]), float(fields[2])
n, fps = int(sys.argv[2]), float(sys.argv[3])
assert codec == "h264", codec
assert frames == n, (frames, n)
assert abs(duration - n / fps) < 1.5 / fps, (duration, n / fps)
PY
python3 - "$run/result.json" <<'PY' || fail "result.json lists the renders"
import json, sys
r = json.load(open(sys.argv[1]))
views = {x["view"]: x for x in r["outputs"]["renders"]}
assert views["endcap"]["video_frames"] == r["outputs"]["snapshots"], views
assert "renders/endcap.mp4" in views["endcap"]["files"]
assert r["cost"]["rendering"]["render_seconds"] > 0
PY
echo "ok: rendering during a run ($n frames)"

# Offline: every view of the run, and of one snapshot file.
for view in endcap middle 3d profile; do
  "$repose" render "$run" --view "$view" --size 320x180 --out "$work/$view.png" --quiet || fail "render $view"
  head -c 8 "$work/$view.png" | od -An -c | grep -q 'P   N   G' || fail "$view.png is not a PNG"
done
"$repose" render "$run/snapshots/snapshot_00000.vtp" --view 3d --size 320x180 --out "$work/one.png" --quiet --no-caption || fail "render one file"
echo "ok: render"

"$repose" video "$run" --view middle --fps 4 --size 320x180 --out "$work/middle.mp4" --quiet || fail "video exited $?"
info=$(probe "$work/middle.mp4")
python3 - "$info" "$n" 4 <<'PY' || fail "offline video: $info (snapshots $n)"
import sys
fields = [f for f in sys.argv[1].replace("\n", ",").split(",") if f]
assert fields[0] == "h264" and int(fields[1]) == int(sys.argv[2]), fields
assert abs(float(fields[2]) - int(sys.argv[2]) / float(sys.argv[3])) < 0.5, fields
PY
echo "ok: video"

# Bad input: the message names what is wrong; nothing is written.
expect_error() {  # expected-text command...
  local text=$1; shift
  if "$@" >"$work/out" 2>"$work/err"; then fail "accepted: $*"; fi
  grep -q -- "$text" "$work/err" || fail "message for '$*' lacks '$text': $(cat "$work/err")"
}
expect_error 'unknown view "side"' "$repose" render "$run" --view side --out "$work/x.png"
expect_error '--size 0x720' "$repose" render "$run" --view endcap --size 0x720 --out "$work/x.png"
expect_error 'does not exist' "$repose" render "$run" --view endcap --out "$work/no/such/dir/x.png"
mkdir "$work/locked" && chmod 555 "$work/locked"
if [ "$(id -u)" != 0 ]; then expect_error 'not writable' "$repose" render "$run" --view endcap --out "$work/locked/x.png"; fi
expect_error 'ending in .mp4' "$repose" video "$run" --view endcap --out "$work/x.avi"
expect_error 'even number' "$repose" video "$run" --view endcap --size 321x180 --out "$work/x.mp4"
# Hand-written snapshots: one missing its velocity array, one with a short diameter array.
broken="$work/broken"; mkdir -p "$broken/snapshots"
write_vtp() {  # file diameters velocity(yes/no)
  python3 - "$@" <<'PY'
import sys
path, diameters, with_velocity = sys.argv[1], sys.argv[2], sys.argv[3] == "yes"
field = "".join(f'<DataArray type="Float64" Name="{n}" NumberOfTuples="1" NumberOfComponents="{c}" format="ascii">{v}</DataArray>'
                for n, c, v in [("time_s", 1, "0.5"), ("drum_radius_m", 1, "0.035"), ("drum_length_m", 1, "0.03"),
                                ("drum_angle_rad", 1, "0"), ("omega_rad_s", 1, "2.09"), ("gravity_m_s2", 3, "0 -9.81 0")])
velocity = '<DataArray type="Float64" Name="velocity" NumberOfComponents="3" format="ascii">0 0 0 0 0 0</DataArray>' if with_velocity else ""
open(path, "w").write(f"""<?xml version="1.0"?>
<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">
<PolyData><FieldData>{field}</FieldData>
<Piece NumberOfPoints="2" NumberOfVerts="2" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">
<PointData><DataArray type="UInt32" Name="id" format="ascii">0 1</DataArray>
<DataArray type="Float64" Name="diameter" format="ascii">{diameters}</DataArray>{velocity}</PointData>
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 -0.02 0.01 0.003 -0.02 0.01</DataArray></Points>
<Verts><DataArray type="Int64" Name="connectivity" format="ascii">0 1</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">1 2</DataArray></Verts>
</Piece></PolyData></VTKFile>
""")
PY
}
write_vtp "$work/good.vtp" "0.0025 0.0025" yes
"$repose" render "$work/good.vtp" --view endcap --size 64x64 --out "$work/good.png" --quiet || fail "the hand-written snapshot itself is unreadable"
write_vtp "$broken/snapshots/snapshot_00000.vtp" "0.0025 0.0025" no
expect_error 'no point array "velocity"' "$repose" render "$broken" --view endcap --out "$work/x.png"
expect_error 'no point array "velocity"' "$repose" video "$broken" --view endcap --out "$work/x.mp4"
expect_error 'no point array "velocity"' "$repose" measure "$broken"
write_vtp "$work/short.vtp" "0.0025" yes
expect_error 'ASCII array "diameter" holds 1 values, its element declares 2' "$repose" measure "$work/short.vtp"
sed 's/Name="drum_radius_m"/Name="drum_size"/' "$work/good.vtp" > "$work/nofield.vtp"
expect_error 'no field data "drum_radius_m"' "$repose" measure "$work/nofield.vtp"
expect_error 'no field data "drum_radius_m"' "$repose" render "$work/nofield.vtp" --view 3d --out "$work/x.png"
expect_error 'ASCII array "diameter" holds 1 values, its element declares 2' "$repose" render "$work/short.vtp" --view middle --out "$work/x.png"
head -c 2000 "$run/snapshots/snapshot_00000.vtp" > "$work/truncated.vtp"
expect_error 'truncated.vtp' "$repose" render "$work/truncated.vtp" --view endcap --out "$work/x.png"
expect_error 'truncated.vtp' "$repose" video "$work/truncated.vtp" --view endcap --out "$work/x.mp4"
[ ! -e "$work/x.png" ] && [ ! -e "$work/x.mp4" ] || fail "a failed command left an output file"
ls "$work" | grep -q '\.tmp\.' && fail "a temporary file was left behind"
expect_error 'output.renders\[0\].view' "$repose" run "$root/configs/examples/quickstart.json" --out "$work/bad" --quiet \
  --set 'output.renders=[{"view":"side"}]'
echo "ok: bad render input"
