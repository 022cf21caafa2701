#!/usr/bin/env bash
# repose and LAMMPS on the same drum, the same settled bed and the same constants (k_n,
# dashpots for the same restitution, mu, mu_w, dt, grain count, steps), in one run so that
# the ratio is measured under the same machine load. Usage:
#   bench/peers/compare_lammps.sh [GRAINS (29000)] [STEPS (2000)]
# Needs `lmp` (apt-get install --no-install-recommends lammps; without the flag it pulls
# ParaView, which removes libvtk9-dev) and, for 2 ranks, mpirun.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
repose=${REPOSE:-$root/build/repose}
grains=${1:-29000}
steps=${2:-2000}
command -v lmp >/dev/null || { echo "lmp not found: apt-get install --no-install-recommends lammps"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

repose_rate() {  # threads
  "$repose" bench --grains "$grains" --steps "$steps" --threads "$1" --json --export-lammps "$dir" |
    python3 -c "import json,sys; r=json.loads(sys.stdin.read().splitlines()[-1]); print(r['particle_steps_per_second'])"
}
lammps_rate() {  # ranks
  local cmd=(lmp -in "$root/bench/peers/drum.lmp" -var dir "$dir" -var steps "$steps" -log none -screen "$dir/lmp.out")
  if [ "$1" -gt 1 ]; then cmd=(mpirun --allow-run-as-root --oversubscribe -np "$1" "${cmd[@]}"); fi
  OMP_NUM_THREADS=1 "${cmd[@]}" >/dev/null 2>&1 || { cat "$dir/lmp.out" >&2; return 1; }
  # "Loop time of T on P procs for S steps with N atoms"
  python3 - "$dir/lmp.out" <<'PY'
import re, sys
m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", open(sys.argv[1]).read())
t, p, s, n = m[-1]
print(int(n) * int(s) / float(t))
PY
}

r1=$(repose_rate 1)   # also writes the bed and constants LAMMPS reads
l1=$(lammps_rate 1)
r2=$(repose_rate 2)
l2=$(lammps_rate 2)
python3 - "$grains" "$steps" "$r1" "$l1" "$r2" "$l2" <<'PY'
import sys
g, s = sys.argv[1], sys.argv[2]
r1, l1, r2, l2 = map(float, sys.argv[3:])
print(f"drum of {g} grains, {s} steps, particle-steps per second")
print(f"  1 thread / rank : repose {r1:.3e}   LAMMPS {l1:.3e}   repose / LAMMPS = {r1 / l1:.2f}")
print(f"  2 threads/ranks : repose {r2:.3e}   LAMMPS {l2:.3e}   repose / LAMMPS = {r2 / l2:.2f}")
print(f"  scaling 1 -> 2  : repose {r2 / r1:.2f}x   LAMMPS {l2 / l1:.2f}x")
PY
