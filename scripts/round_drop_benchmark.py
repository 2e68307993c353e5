#!/usr/bin/env python3
"""The round drop's spreading diameter against Figueiredo et al. (2016).

Reads RUN/probes.csv of `cases/drop_axisymmetric.toml` runs (column `diameter`) and prints, in units
of D and D/V (0.02 m, 0.02 s), the first maximum of D/D0 (before t = 2.8 D/V), the recoil minimum
after it (before 4.2 D/V) and the plateau of the second spreading (the largest D/D0 from the minimum
to t = 5 D/V), each with its time and its deviation from the benchmark's middle value, and the
largest step of D/D0 between two probe rows after the first maximum (a rim ring leaving or joining
the body shows as a step of several r0/D); for two or more runs (coarse to fine), the relative change
of each event between consecutive runs.
Usage: scripts/round_drop_benchmark.py RUN [RUN ...]
"""
import csv
import sys

D, T = 0.02, 0.02
BENCH = {"max": (1.71, 2.1), "min": (1.455, 3.35), "plateau": (1.56, 4.75)}


def events(path):
    rows = list(csv.DictReader(open(path)))
    t = [float(r["t"]) / T for r in rows]
    d = [float(r["diameter"]) / D for r in rows]
    i1 = max((i for i in range(len(t)) if t[i] < 2.8), key=lambda i: d[i])
    i2 = min((i for i in range(i1, len(t)) if t[i] < 4.2), key=lambda i: d[i])
    i3 = max((i for i in range(i2, len(t)) if t[i] <= 5.0 + 1e-9), key=lambda i: d[i])
    step = max((abs(d[i] - d[i - 1]), t[i]) for i in range(i1 + 1, len(t)))
    return {"max": (d[i1], t[i1]), "min": (d[i2], t[i2]), "plateau": (d[i3], t[i3])}, step


def main():
    runs = []
    for path in sys.argv[1:]:
        ev, (step, t_step) = events(path + "/probes.csv")
        runs.append((path, ev))
        parts = []
        for k, (v, tv) in ev.items():
            b, tb = BENCH[k]
            parts.append(f"{k} {v:.4f} at {tv:.3f} ({100 * (v / b - 1):+.2f} %, t {100 * (tv / tb - 1):+.1f} %)")
        print(f"{path}: " + "; ".join(parts) + f"; largest step {step:.4f} at {t_step:.2f}")
    for (pa, a), (pb, b) in zip(runs, runs[1:]):
        change = "; ".join(f"{k} {100 * (b[k][0] / a[k][0] - 1):+.2f} %" for k in a)
        print(f"{pa} -> {pb}: {change}")


if __name__ == "__main__":
    main()
