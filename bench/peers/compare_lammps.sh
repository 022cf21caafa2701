#!/usr/bin/env bash
# repose and LAMMPS on the same drum, the same settled bed and the same constants (k_n,
# dashpots for the same restitution, mu, mu_w, dt, grain count, steps), in one run so that
# the ratio is measured under the same machine load. Usage:
#   [REPEATS=3] bench/peers/compare_lammps.sh [GRAINS (29000)] [STEPS (2000)]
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

# The machine's load drifts between runs, so each program is timed REPEATS times, the two
# alternating, and every adjacent pair gives a ratio; the median of those is the figure.
repeats=${REPEATS:-3}
repose_rate 1 > /dev/null  # writes the bed and constants LAMMPS reads
rows=()
for ((k = 1; k <= repeats; k++)); do
  rows+=("$(repose_rate 1) $(lammps_rate 1) $(repose_rate 2) $(lammps_rate 2)")
done
python3 - "$grains" "$steps" "${rows[@]}" <<'PY'
import statistics, sys
g, s = sys.argv[1], sys.argv[2]
rows = [list(map(float, r.split())) for r in sys.argv[3:]]
print(f"drum of {g} grains, {s} steps, particle-steps per second; {len(rows)} alternating rounds")
for k, (r1, l1, r2, l2) in enumerate(rows, 1):
    print(f"  round {k}: 1 thread/rank repose {r1:.3e} LAMMPS {l1:.3e} ratio {r1 / l1:.2f}; "
          f"2 threads/ranks repose {r2:.3e} LAMMPS {l2:.3e} ratio {r2 / l2:.2f}; repose 2/1 {r2 / r1:.2f}x")
med = lambda xs: statistics.median(xs)
print(f"  median repose / LAMMPS: 1 thread/rank {med([r[0] / r[1] for r in rows]):.2f}, "
      f"2 threads/ranks {med([r[2] / r[3] for r in rows]):.2f}; "
      f"repose 1 -> 2 threads {med([r[2] / r[0] for r in rows]):.2f}x, LAMMPS 1 -> 2 ranks {med([r[3] / r[1] for r in rows]):.2f}x")
# LAMMPS here is bimodal from one run to the next (about 5.4e6 or 7.3e6 at 29,000 grains):
# judged against its fastest run as well, so that a slow LAMMPS run cannot flatter repose.
print(f"  median repose / fastest LAMMPS run: 1 thread/rank {med([r[0] for r in rows]) / max(r[1] for r in rows):.2f}, "
      f"2 threads/ranks {med([r[2] for r in rows]) / max(r[3] for r in rows):.2f}")
PY
