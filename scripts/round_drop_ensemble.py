#!/usr/bin/env python3
"""Tables of scripts/round_drop_ensemble.sh: for each cell (a model at a resolution, or a variant of
the regularisation), the mean over its members of the first maximum, the recoil minimum,
D(4.7 D/V) (D/D0; scripts/round_drop_benchmark.py's events) and the foot on the plate at the recoil
minimum ((contact_width + r0)/D0: below the minimum where the contact line has receded under the
rim, equal to it where the rim stands on the plate), each with its standard error sd/sqrt(n), the
two extrema with their mean time [D/V]; then the change of the means between consecutive
resolutions, or against the shipped settings, with the standard error of that change. Also the
most particles shed, the closest pair over the local spacing after impact (lowest over members)
and the median wall time. A member that stopped is counted and left out of the means.
Usage: scripts/round_drop_ensemble.py OUT convergence|sensitivity NAME [NAME ...]
"""
import csv
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from round_drop_benchmark import D, T  # noqa: E402
from round_drop_slip import result  # noqa: E402

EVENTS = ("max", "min", "d47", "foot")


def foot_at(run, t_dv):
    """The foot on the plate, (contact_width + r0)/D0, at the probe row of time t_dv [D/V]."""
    rows = list(csv.DictReader(open(run / "probes.csv")))
    row = min(rows, key=lambda r: abs(float(r["t"]) / T - t_dv))
    r0 = (float(row["diameter"]) - float(row["body_width"]))
    return (float(row["contact_width"]) + r0) / D


def cell(directory):
    members = []
    for run in sorted(d for d in directory.iterdir() if d.is_dir()):
        m = result(run)
        if m and not m["stopped"]:
            m["foot"] = foot_at(run, m["min"][1])
        members.append(m)
    done = [m for m in members if m and not m["stopped"]]
    out = {"n": len(done), "stopped": sum(1 for m in members if m and m["stopped"])}
    for e in EVENTS:
        values = [m[e][0] if isinstance(m[e], tuple) else m[e] for m in done]
        mean = statistics.fmean(values) if values else float("nan")
        se = statistics.stdev(values) / len(values) ** 0.5 if len(values) > 1 else float("nan")
        out[e] = (mean, se)
        if done and isinstance(done[0][e], tuple):
            out[e + "_t"] = statistics.fmean(m[e][1] for m in done)
    out["shed"] = max((m["shed"] for m in members if m), default=0)
    out["pair"] = min((m["pair"] for m in members if m), default=float("nan"))
    seconds = [float(m["seconds"]) for m in members if m and m["seconds"] != "?"]
    out["seconds"] = statistics.median(seconds) if seconds else float("nan")
    return out


def value(c, e):
    mean, se = c[e]
    at = f" at {c[e + '_t']:.2f}" if e + "_t" in c else ""
    return f"{mean:.4f} ± {se:.4f}{at}"


def change(a, b, e):
    (ma, sa), (mb, sb) = a[e], b[e]
    rel = mb / ma - 1
    se = (mb / ma) * ((sa / ma) ** 2 + (sb / mb) ** 2) ** 0.5
    return f"{100 * rel:+.2f} ± {100 * se:.2f} %".replace("-", "−")


def table(rows, label):
    print(f"| {label} | n (stopped) | first max | recoil min | D(4.7) | foot at the minimum | shed (most) | closest pair (local) | wall s (median) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, c in rows:
        print(f"| {name} | {c['n']} ({c['stopped']}) | " + " | ".join(value(c, e) for e in EVENTS)
              + f" | {c['shed']} | {c['pair']:.1e} | {c['seconds']:.0f} |")


def main():
    out, study, names = Path(sys.argv[1]), sys.argv[2], sys.argv[3:]
    for name in names:
        # The cells are the folders the shell script made: resolutions coarse to fine, or the
        # shipped variant first and the others after it.
        base = out / study / (name if study == "convergence" else f"wi{name}")
        cells = [d.name for d in base.iterdir() if d.is_dir()]
        if study == "convergence":
            keys = sorted(cells, key=lambda r0: -float(r0))
        else:
            keys = sorted(cells, key=lambda v: (v != "shipped", v))
        rows = [(k, cell(base / k)) for k in keys]
        print(f"\n{study} {name}")
        table(rows, "r0" if study == "convergence" else "variant")
        pairs = zip(rows, rows[1:]) if study == "convergence" else ((rows[0], r) for r in rows[1:])
        for (ka, a), (kb, b) in pairs:
            print(f"{ka} -> {kb}: " + "; ".join(f"{e} {change(a, b, e)}" for e in EVENTS))


if __name__ == "__main__":
    main()
