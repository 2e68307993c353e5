#!/usr/bin/env bash
# How much the round drop's recoil minimum depends on the regularisation: Oldroyd-B at Wi = 1 and 2,
# on a no-slip plate and with `walls.slip_length` = 1 mm, each with the shipped settings and with the
# artificial stress's coefficient halved, its pair weight switched to `excess`, and the artificial
# viscosity α halved; then a table of each run's recoil minimum and its change against the shipped
# settings (docs/axisymmetric.md quotes it). Two runs at a time on one thread each; resumable.
# Usage: scripts/round_drop_sensitivity.sh [R0]   (default 2e-4, the shipped spacing; OUT=, BIN=)
set -euo pipefail
cd "$(dirname "$0")/.."
R0="${1:-2e-4}"
OUT="${OUT:-target/round-sensitivity}/$R0"
BIN="${BIN:-target/release/ptt-sph}"
[ "$BIN" = target/release/ptt-sph ] && cargo build --release -q
declare -A VARIANT=(
    [shipped]=""
    [coefficient_half]="artificial_stress.coefficient=0.3"
    [excess]="artificial_stress.pair_weight=excess"
    [alpha_half]="fluid.artificial_viscosity=0.05"
)
source scripts/round_drop_runs.sh
run() { # wi slip variant
    # shellcheck disable=SC2086  # a variant's sets are words
    round_drop_run "$OUT/wi$1/slip$2/$3" model.we="$1" walls.slip_length="$2" \
        discretisation.spacing="$R0" ${VARIANT[$3]}
}
jobs=()
for wi in 1 2; do
    for slip in 0 1e-3; do
        for v in shipped coefficient_half excess alpha_half; do jobs+=("$wi $slip $v"); done
    done
done
in_pairs run "${jobs[@]}"
python3 - "$OUT" <<'PY'
import sys
from pathlib import Path
sys.path.insert(0, "scripts")
from round_drop_benchmark import events
out = Path(sys.argv[1])
print("| Wi | ℓ | shipped | coefficient 0.3 | excess weight | α = 0.05 |")
print("| --- | --- | --- | --- | --- | --- |")
for wi in ("1", "2"):
    for slip in ("0", "1e-3"):
        base = None
        cells = []
        for v in ("shipped", "coefficient_half", "excess", "alpha_half"):
            run = out / f"wi{wi}" / f"slip{slip}" / v
            seconds = (run.parent / (v + ".seconds")).read_text().strip()
            if "diverged" in (run.parent / (v + ".log")).read_text():
                cells.append(f"stopped ({seconds} s)")
                continue
            d, t = events(run / "probes.csv")[0]["min"]
            if base is None:
                base = d
                cells.append(f"{d:.4f} at {t:.2f} ({seconds} s)")
            else:
                change = f"{100 * (d / base - 1):+.1f}".replace("-", "−")
                cells.append(f"{d:.4f} at {t:.2f}, {change} % ({seconds} s)")
        print(f"| {wi} | {'1 mm' if slip != '0' else '0'} | " + " | ".join(cells) + " |")
PY
