"""Largest relative differences of the drop's body width and height between runs at consecutive
resolutions: compare_probes.py DIR OFFSET R0 [R0 ...] reads DIR/R0/probes.csv, interpolates the finer
run linearly onto the coarser run's probe times, and prints max |finer/coarser - 1| with its time
(probe time + OFFSET), over the whole common span and from 8 ms after the start on."""
import csv
import sys
from bisect import bisect_left


def load(path, column):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [float(r["t"]) for r in rows], [float(r[column]) for r in rows]


def interp(ts, ys, t):
    k = min(max(bisect_left(ts, t), 1), len(ts) - 1)
    w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
    return ys[k - 1] + w * (ys[k] - ys[k - 1])


def largest(a, b, after=0.0):
    (ta, ya), (tb, yb) = a, b
    end = min(ta[-1], tb[-1])
    diffs = [(abs(interp(tb, yb, t) / y - 1.0), t) for t, y in zip(ta, ya) if after <= t <= end]
    return max(diffs) if diffs else (float("nan"), float("nan")), end


def main():
    folder, offset, spacings = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
    for column in ("body_width", "height"):
        runs = {r: load(f"{folder}/{r}/probes.csv", column) for r in spacings}
        for coarse, fine in zip(spacings, spacings[1:]):
            (d, t), end = largest(runs[coarse], runs[fine])
            (d_late, t_late), _ = largest(runs[coarse], runs[fine], after=0.008)
            late = (
                f"from t = {0.008 + offset:.4f} s on {100 * d_late:.2f} % at t = {t_late + offset:.4f} s"
                if d_late == d_late
                else "the runs end within 8 ms"
            )
            print(
                f"{column} {coarse} vs {fine}: max {100 * d:.2f} % at t = {t + offset:.4f} s; {late} "
                f"(runs compared to t = {end + offset:.4f} s)"
            )


main()
