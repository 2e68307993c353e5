#!/usr/bin/env bash
# The round Oldroyd-B drop (cases/drop_axisymmetric.toml) against Figueiredo et al. (2016) at each
# spacing given (coarse to fine), with each run's wall time, then the benchmark's three events and
# their changes between consecutive spacings (scripts/round_drop_benchmark.py).
# Usage: scripts/round_drop_benchmark.sh [r0 ...]   (default 5e-4 4e-4 2.5e-4 2e-4 1.6e-4; THREADS=N).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -gt 0 ]; then SPACINGS=("$@"); else SPACINGS=(5e-4 4e-4 2.5e-4 2e-4 1.6e-4); fi
OUT="${OUT:-target/round-drop}"
mkdir -p "$OUT"
cargo build --release -q
for r0 in "${SPACINGS[@]}"; do
    args=(--headless cases/drop_axisymmetric.toml --no-frames --overwrite --out "$OUT/$r0"
          --set "discretisation.spacing=$r0")
    [ -n "${THREADS:-}" ] && args+=(--threads "$THREADS")
    start=$(date +%s)
    target/release/ptt-sph "${args[@]}" > "$OUT/$r0.log" 2>&1 || { echo "r0=$r0 failed: $OUT/$r0.log"; exit 1; }
    echo "r0=$r0 done in $(( $(date +%s) - start )) s"
done
python3 scripts/round_drop_benchmark.py "${SPACINGS[@]/#/$OUT/}"
