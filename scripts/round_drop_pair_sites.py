#!/usr/bin/env python3
"""Where a round drop's particles pair: for every EVERY-th frame of RUN/vtk/*.vtp (a run with `--vtk`),
the fluid particles whose nearest fluid neighbour is closer than THRESHOLD·r0, how many of them lie
within 3 r0 of the axis, and the range of their r and z (in r0). The VTK output has no plane masses,
so the threshold is on r0, not on each particle's own spacing (probes.csv's `min_pair_local`).
Needs the vtk package: target/venv/bin/python (scripts/test.sh makes it).
Usage: target/venv/bin/python scripts/round_drop_pair_sites.py RUN R0 [THRESHOLD=0.25] [EVERY=8]
"""
import glob
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def nearest(points):
    """Distance from each point to its nearest other point (blocks of 512 rows, all pairs)."""
    out = np.empty(len(points))
    for a in range(0, len(points), 512):
        block = points[a : a + 512]
        d2 = ((block[:, None, :] - points[None, :, :]) ** 2).sum(-1)
        d2[np.arange(len(block)), np.arange(a, a + len(block))] = np.inf
        out[a : a + len(block)] = np.sqrt(d2.min(1))
    return out


run, r0 = sys.argv[1], float(sys.argv[2])
threshold = float(sys.argv[3]) if len(sys.argv) > 3 else 0.25
every = int(sys.argv[4]) if len(sys.argv) > 4 else 8
print(f"| t [s] | fluid | closer than {threshold} r0 | of them within 3 r0 of the axis | r/r0 | z/r0 |")
print("| --- | --- | --- | --- | --- | --- |")
for path in sorted(glob.glob(f"{run}/vtk/*.vtp"))[::every]:
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    t = vtk_to_numpy(data.GetFieldData().GetArray("TimeValue"))[0]
    point = data.GetPointData()
    fluid = vtk_to_numpy(point.GetArray("kind")) == 0
    r = vtk_to_numpy(point.GetArray("r"))[fluid] / r0
    z = vtk_to_numpy(point.GetArray("z"))[fluid] / r0
    close = nearest(np.c_[r, z]) < threshold
    if not close.any():
        print(f"| {t:.4f} | {fluid.sum()} | 0 | | | |")
        continue
    rc, zc = r[close], z[close]
    print(f"| {t:.4f} | {fluid.sum()} | {close.sum()} | {(rc < 3).sum()} | "
          f"{rc.min():.1f}–{rc.max():.1f} | {zc.min():.1f}–{zc.max():.1f} |")
