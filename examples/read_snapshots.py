#!/usr/bin/env python3
"""Example 4: reading repose's snapshots with VTK's own Python module (Debian: python3-vtk9).

    python3 examples/read_snapshots.py RUN_DIR [OUT.csv]

Prints, for each snapshot of a run (RUN_DIR/snapshots/*.vtp, in time order), the time, the
number of grains, their mean speed and the height of the bed's centre of mass, and writes the
same as CSV when OUT.csv is given. Each .vtp is VTK XML PolyData: points are the grain centres
(m); point data `id`, `diameter` (m), `velocity` (m/s); field data describe the drum
(`drum_radius_m`, `drum_length_m`, `omega_rad_s`, `time_s`, `gravity_m_s2`, ...). ParaView
opens RUN_DIR/snapshots.pvd directly as a time series (docs/images-and-videos.md).
"""
import glob
import math
import os
import sys

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def read(path):
    """One snapshot as plain lists (VTK's numpy_support gives arrays, if numpy is there)."""
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    field, points = poly.GetFieldData(), poly.GetPointData()
    velocity, diameter = points.GetArray("velocity"), points.GetArray("diameter")
    n = poly.GetNumberOfPoints()
    return {
        "time_s": field.GetArray("time_s").GetValue(0),
        "radius_m": field.GetArray("drum_radius_m").GetValue(0),
        "positions": [poly.GetPoint(i) for i in range(n)],
        "velocity": [velocity.GetTuple3(i) for i in range(n)],
        "diameter": [diameter.GetValue(i) for i in range(n)],
    }


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    files = sorted(glob.glob(os.path.join(sys.argv[1], "snapshots", "*.vtp")))
    if not files:
        sys.exit(f"{sys.argv[1]}: no snapshots/*.vtp (was the run made with output.snapshots = false?)")
    rows = []
    for path in files:
        s = read(path)
        mass = [d ** 3 for d in s["diameter"]]  # density cancels in the centre of mass
        speeds = [math.sqrt(vx * vx + vy * vy + vz * vz) for vx, vy, vz in s["velocity"]]
        mean_speed = sum(speeds) / len(speeds)
        centre_y = sum(m * p[1] for m, p in zip(mass, s["positions"])) / sum(mass)
        rows.append((s["time_s"], len(mass), mean_speed, centre_y))
        print(f"t = {s['time_s']:.3f} s: {len(mass)} grains, mean speed {mean_speed:.4f} m/s, "
              f"centre of mass {centre_y / s['radius_m']:+.3f} R above the axis")
    if len(sys.argv) > 2:
        with open(sys.argv[2], "w") as out:
            out.write("time_s,grains,mean_speed_m_s,centre_y_m\n")
            for r in rows:
                out.write(",".join(f"{v:.6g}" for v in r) + "\n")
    if not all(math.isfinite(r[2]) for r in rows):
        sys.exit("a snapshot has a non-finite speed")


if __name__ == "__main__":
    main()
