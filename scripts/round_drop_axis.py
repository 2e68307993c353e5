#!/usr/bin/env python3
"""What the round drop's rings do near the axis, read from every EVERY-th frame of RUN/vtk/*.vtp (a
run with `--vtk`); lengths in r0. Needs the vtk package: target/venv/bin/python (scripts/test.sh
makes it).

  pairs RUN R0 [THRESHOLD=0.25] [EVERY=8]: the fluid particles whose nearest fluid neighbour is
      closer than THRESHOLD·r0, how many of them lie within 3 r0 of the axis, the range of their r
      and z, and how many have that neighbour more along r than along z. The VTK output has no
      plane masses, so the threshold is on r0, not on each particle's own spacing (probes.csv's
      `min_pair_local`).
  bands RUN R0 [EVERY=4]: in bands of r (0–1.4, 1.4–2.6, 2.6–4 and 4–6 r0, above z = 1 r0) the
      number of rings and their median τ_rr, τ_θθ and v_r/r. Near the axis the continuum has
      τ_rr = τ_θθ and a v_r/r that varies smoothly from band to band.
  columns RUN R0 [EVERY=4]: the first five columns of the starting lattice (rings that started at
      r = 0.5, 1.5, … 4.5 r0), followed: per column the median r of its rings between z = 1 and
      12 r0, as a multiple of the first column's, and their median τ_θθ/τ_rr; and how many rings
      of the first column have their nearest fluid neighbour closer than 0.25 r0 in that column
      too. A velocity linear in r near the axis keeps the ratios 1 : 3 : 5 : 7 : 9.

Usage: target/venv/bin/python scripts/round_drop_axis.py pairs|bands|columns RUN R0 [...]
"""
import glob
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

BANDS = [(0.0, 1.4), (1.4, 2.6), (2.6, 4.0), (4.0, 6.0)]


def frames(run, r0, every):
    """(t, fluid fields in r0 and SI) of every `every`-th frame."""
    for path in sorted(glob.glob(f"{run}/vtk/*.vtp"))[::every]:
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(path)
        reader.Update()
        data = reader.GetOutput()
        point = data.GetPointData()
        field = lambda name: vtk_to_numpy(point.GetArray(name))  # noqa: E731
        fluid = field("kind") == 0
        t = vtk_to_numpy(data.GetFieldData().GetArray("TimeValue"))[0]
        yield t, {
            "r": field("r")[fluid] / r0,
            "z": field("z")[fluid] / r0,
            "v_r": field("velocity")[fluid, 0],
            "tau_rr": field("tau_xx")[fluid],
            "tau_tt": field("tau_tt")[fluid],
        }


def nearest(points):
    """Index of each point's nearest other point (blocks of 512 rows, all pairs)."""
    out = np.empty(len(points), dtype=int)
    for a in range(0, len(points), 512):
        block = points[a : a + 512]
        d2 = ((block[:, None, :] - points[None, :, :]) ** 2).sum(-1)
        d2[np.arange(len(block)), np.arange(a, a + len(block))] = np.inf
        out[a : a + len(block)] = d2.argmin(1)
    return out


def pairs(run, r0, threshold=0.25, every=8):
    print(f"| t [s] | fluid | closer than {threshold} r0 | within 3 r0 of the axis | r/r0 | z/r0 "
          "| neighbour more along r |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for t, f in frames(run, r0, every):
        x = np.c_[f["r"], f["z"]]
        j = nearest(x)
        gap = x[j] - x
        close = np.hypot(gap[:, 0], gap[:, 1]) < threshold
        if not close.any():
            print(f"| {t:.4f} | {len(x)} | 0 | | | | |")
            continue
        r, z = f["r"][close], f["z"][close]
        along_r = (np.abs(gap[close, 0]) > np.abs(gap[close, 1])).sum()
        print(f"| {t:.4f} | {len(x)} | {close.sum()} | {(r < 3).sum()} | {r.min():.1f}–{r.max():.1f} "
              f"| {z.min():.1f}–{z.max():.1f} | {along_r} |")


def bands(run, r0, every=4):
    print("| t [s] | " + " | ".join(f"r = {lo}–{hi} r0: n, τ_rr, τ_θθ [Pa], v_r/r [1/s]"
                                    for lo, hi in BANDS) + " |")
    print("| --- |" + " --- |" * len(BANDS))
    for t, f in frames(run, r0, every):
        cells = []
        for lo, hi in BANDS:
            c = (f["r"] >= lo) & (f["r"] < hi) & (f["z"] > 1)
            if not c.any():
                cells.append("")
                continue
            k = np.median(f["v_r"][c] / (f["r"][c] * r0))
            cells.append(f"{c.sum()}, {np.median(f['tau_rr'][c]):.0f}, {np.median(f['tau_tt'][c]):.0f}, {k:.1f}")
        print(f"| {t:.4f} | " + " | ".join(cells) + " |")


def columns(run, r0, every=4):
    frame = frames(run, r0, every)
    _, start = next(frame)
    column = np.rint(start["r"] - 0.5).astype(int)  # the fluid keeps its order from frame to frame
    print("| t [s] | " + " | ".join(f"column {k + 1}: r/r0 (× r_1), τ_θθ/τ_rr" for k in range(5))
          + " | column 1: rings paired within it |")
    print("| --- |" + " --- |" * 6)
    for t, f in frame:
        if f["z"].min() > 1:
            continue  # before the impact
        ring = (f["z"] > 1) & (f["z"] < 12)
        r_first = np.median(f["r"][ring & (column == 0)])
        cells = []
        for k in range(5):
            c = ring & (column == k)
            r = np.median(f["r"][c])
            tau_rr, tau_tt = np.median(f["tau_rr"][c]), np.median(f["tau_tt"][c])
            ratio = f"{tau_tt / tau_rr:.2f}" if tau_rr != 0 else "—"
            cells.append(f"{r:.2f} ({r / r_first:.2f}), {ratio}")
        x = np.c_[f["r"], f["z"]]
        j = nearest(x)
        first = np.flatnonzero(ring & (column == 0))
        close = np.hypot(*(x[j[first]] - x[first]).T) < 0.25
        paired = (close & (column[j[first]] == 0)).sum()
        print(f"| {t:.4f} | " + " | ".join(cells) + f" | {paired} of {len(first)} |")


if __name__ == "__main__":
    if len(sys.argv) < 4 or sys.argv[1] not in ("pairs", "bands", "columns"):
        sys.exit(__doc__)
    mode, run, r0, rest = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4:]
    if mode == "pairs":
        pairs(run, r0, *[cast(x) for cast, x in zip((float, int), rest)])
    else:
        {"bands": bands, "columns": columns}[mode](run, r0, *[int(x) for x in rest[:1]])
