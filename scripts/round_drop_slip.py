#!/usr/bin/env python3
"""Tables of scripts/round_drop_slip.sh: for each model and slip length, each pair weight's first
maximum, recoil minimum and D(4.7 D/V) (D/D0 against t in D/V; scripts/round_drop_benchmark.py's
events) at each r0, the changes between consecutive resolutions, the most particles shed, the
closest pair over the local spacing after impact, and the wall time; a run that stopped shows
where.
Usage: scripts/round_drop_slip.py OUT MODEL [MODEL ...]
"""
import csv
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from round_drop_benchmark import D, T, events  # noqa: E402

R0 = ["4e-4", "2.5e-4", "1.6e-4"]


def at(path, t_dv):
    rows = list(csv.DictReader(open(path)))
    row = min(rows, key=lambda r: abs(float(r["t"]) / T - t_dv))
    return float(row["diameter"]) / D


def beside(run, suffix, missing):
    """The text of the file the shell script writes next to RUN (RUN.log, RUN.seconds)."""
    path = run.parent / (run.name + suffix)
    return path.read_text().strip() if path.exists() else missing


def result(run):
    if not (run / "summary.json").exists():
        return None
    probes = run / "probes.csv"
    seconds = beside(run, ".seconds", "?")
    stopped = re.search(r"diverged at step \d+ \(t = ([0-9.]+) s\): (.*)", beside(run, ".log", ""))
    rows = [r for r in csv.DictReader(open(probes)) if float(r["t"]) > 0.03]
    out = {"seconds": seconds, "stopped": stopped and f"stopped at {float(stopped.group(1)) / T:.2f} D/V ({stopped.group(2)[:60]})"}
    out["shed"] = max((int(float(r["shed"])) for r in rows), default=0)
    out["pair"] = min((float(r["min_pair_local"]) for r in rows), default=float("nan"))
    if not stopped:
        ev = events(probes)[0]
        out.update(max=ev["max"], min=ev["min"], d47=at(probes, 4.7))
    return out


def change(a, b):
    return f"{100 * (b / a - 1):+.1f} %"


def main():
    out = Path(sys.argv[1])
    for model in sys.argv[2:]:
        for slip in ["0", "1e-3"]:
            print(f"\n{model}, walls.slip_length = {slip}\n")
            print("| weight | r0 | first max | recoil min | D(4.7) | shed | closest pair (local) | wall s |")
            print("| --- | --- | --- | --- | --- | --- | --- | --- |")
            for weight in ["seed", "excess"]:
                prev = None
                for r0 in R0:
                    r = result(out / model / weight / f"slip{slip}" / r0)
                    if r is None:
                        print(f"| {weight} | {r0} | not run (yet) | | | | | |")
                        continue
                    if r["stopped"]:
                        print(f"| {weight} | {r0} | {r['stopped']} | | | {r['shed']} | {r['pair']:.4f} | {r['seconds']} |")
                        prev = None
                        continue
                    (mx, tmx), (mn, tmn), d47 = r["max"], r["min"], r["d47"]
                    steps = f" ({change(prev[0], mx)}, {change(prev[1], mn)}, {change(prev[2], d47)})" if prev else ""
                    recoil = f"{mn:.4f} at {tmn:.2f}" if mn < mx else "none"
                    print(f"| {weight} | {r0} | {mx:.4f} at {tmx:.2f} | {recoil} | {d47:.4f}{steps} | {r['shed']} | {r['pair']:.4f} | {r['seconds']} |")
                    prev = (mx, mn, d47)

    # The recoil at a glance: the recoil minimum and D(4.7) at each r0 for every model, weight and slip
    # length, and how far apart the two weights are at the finest r0.
    print("\n| model | ℓ | weight | recoil min 4e-4 / 2.5e-4 / 1.6e-4 | D(4.7) 4e-4 / 2.5e-4 / 1.6e-4 |")
    print("| --- | --- | --- | --- | --- |")
    for model in sys.argv[2:]:
        for slip in ["0", "1e-3"]:
            finest = {}
            for weight in ["seed", "excess"]:
                rs = [result(out / model / weight / f"slip{slip}" / r0) for r0 in R0]
                cell = lambda r, k: "—" if r is None else ("stopped" if r["stopped"] else f"{(r[k][0] if k == 'min' else r[k]):.4f}")
                if rs[-1] and not rs[-1]["stopped"]:
                    finest[weight] = rs[-1]["min"][0]
                print(f"| {model} | {slip} | {weight} | {' / '.join(cell(r, 'min') for r in rs)} | {' / '.join(cell(r, 'd47') for r in rs)} |")
            if len(finest) == 2:
                print(f"| {model} | {slip} | excess vs seed at 1.6e-4 | {change(finest['seed'], finest['excess'])} | |")


if __name__ == "__main__":
    main()
