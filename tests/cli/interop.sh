#!/usr/bin/env bash
# Beds to and from LAMMPS: a settled bed exported as an atom_style sphere data file and
# imported back gives the same atoms; a text dump in another frame (drum along x, its first
# cap at x = 0.1, radius column) becomes a bed a scene runs from; a dump in the wrong frame, a
# dump without sizes and a non-sphere data file are refused (exit 2) with what to give.
set -euo pipefail
repose=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
scene=$root/tests/calibration/tiny_scene.json
short=(--set phases.transient_rev=0.02 --set phases.measure_rev=0.05 --set phases.settle_max_s=0.1
       --set output.settled_bed=true)

"$repose" run "$scene" "${short[@]}" --out "$work/settle" -q
bed=$work/settle/settled_bed.vtp
[ -f "$bed" ] || fail "no settled bed"

# ---- Export, import, export: the same atoms.
"$repose" export "$bed" --density 1300 --out "$work/bed.data" -q
grep -q "^Atoms # sphere" "$work/bed.data" || fail "the data file has no Atoms # sphere section"
n=$(awk '$2 == "atoms" {print $1; exit}' "$work/bed.data")
[ "$n" -gt 100 ] || fail "the data file declares $n atoms"
"$repose" import "$work/bed.data" --scene "$scene" --out "$work/back.vtp" -q
"$repose" export "$work/back.vtp" --density 1300 --out "$work/back.data" -q
diff <(tail -n +2 "$work/bed.data") <(tail -n +2 "$work/back.data") >/dev/null \
  || fail "export -> import -> export changed the atoms"
echo "ok: $n atoms exported, imported and exported again unchanged"

# ---- A text dump in LAMMPS's frame of another drum setup: file (x, y, z) = (z + 0.1, x, y).
awk -v n="$n" '
  /^Atoms/ {atoms = 1; next} /^Velocities/ {atoms = 0}
  atoms && NF >= 7 {line[++k] = $1 " 1 " ($7 + 0.1) " " $5 " " $6 " " ($3 / 2)}
  END {
    print "ITEM: TIMESTEP"; print 0; print "ITEM: NUMBER OF ATOMS"; print n
    print "ITEM: BOX BOUNDS ff ff ff"; print "0 1"; print "-1 1"; print "-1 1"
    print "ITEM: ATOMS id type x y z radius"
    for (i = 1; i <= k; ++i) print line[i]
  }' "$work/bed.data" >"$work/drum.dump"
"$repose" import "$work/drum.dump" --scene "$scene" --axis x --origin 0.1,0,0 --out "$work/dump_bed.vtp"
"$repose" run "$scene" "${short[@]}" --set fill.from_bed="\"$work/dump_bed.vtp\"" --out "$work/from_dump" -q
python3 - "$work/from_dump/result.json" "$n" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["derived"]["particles"] == int(sys.argv[2]), r["derived"]["particles"]
assert r["theta_middle_deg"]["value"] is not None
PY
echo "ok: a LAMMPS text dump (drum along x, radius column) became a bed and ran"

# ---- Refusals.
rc=0; "$repose" import "$work/drum.dump" --scene "$scene" --out "$work/bad.vtp" 2>"$work/err" || rc=$?
[ $rc = 2 ] || fail "a dump in the wrong frame: exit $rc, expected 2"
grep -q "lies outside the scene's drum.*--axis" "$work/err" || fail "the wrong frame is not explained: $(cat "$work/err")"
[ ! -e "$work/bad.vtp" ] && [ ! -e "$work/bad.vtp.part" ] || fail "a refused import left a file"
sed 's/ITEM: ATOMS id type x y z radius/ITEM: ATOMS id type x y z/' "$work/drum.dump" >"$work/nosize.dump"
rc=0; "$repose" import "$work/nosize.dump" --scene "$scene" --axis x --out "$work/bad.vtp" 2>"$work/err" || rc=$?
[ $rc = 2 ] && grep -q "radius or diameter" "$work/err" || fail "a dump without sizes: exit $rc: $(cat "$work/err")"
sed 's/^Atoms # sphere/Atoms # atomic/' "$work/bed.data" >"$work/atomic.data"
rc=0; "$repose" import "$work/atomic.data" --scene "$scene" --out "$work/bad.vtp" 2>"$work/err" || rc=$?
[ $rc = 2 ] && grep -q "expected atom_style sphere" "$work/err" || fail "atom_style atomic: exit $rc: $(cat "$work/err")"
echo "ok: the wrong frame, a dump without sizes and atom_style atomic are refused, naming what to give"
