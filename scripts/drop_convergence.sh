#!/usr/bin/env bash
# Convergence of the paper PTT drop through and after the impact: runs cases/drop_ptt_impact.toml
# (the paper drop from 0.6 mm above the plate, in its free-fall state) at each spacing given and
# prints, for consecutive spacings, the largest relative difference of the body width and of the
# height, and when it occurs, in the full case's time (t + 0.0260671 s).
# Usage: scripts/drop_convergence.sh [r0 ...]   (default 2e-4 1e-4; END=T for a shorter run, THREADS=N).
# Above r0 = 2e-4 m the plate is within reach of the drop from the start, so the run is not the full
# case's. Measured here on 2 threads to END=0.012: 7 s at 2e-4, 85 s at 1e-4, ~14 min at 5e-5.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -gt 0 ]; then SPACINGS=("$@"); else SPACINGS=(2e-4 1e-4); fi
OUT="${OUT:-target/drop-convergence}"
mkdir -p "$OUT"
cargo build --release -q
for r0 in "${SPACINGS[@]}"; do
    args=(--headless cases/drop_ptt_impact.toml --no-frames --out "$OUT/$r0"
          --set "discretisation.spacing=$r0" --set output.probe_interval=2e-5)
    [ -n "${END:-}" ] && args+=(--end-time "$END")
    [ -n "${THREADS:-}" ] && args+=(--threads "$THREADS")
    start=$(date +%s)
    target/release/ptt-sph "${args[@]}" > "$OUT/$r0.log" 2>&1 || { echo "r0=$r0 failed: $OUT/$r0.log"; exit 1; }
    echo "r0=$r0 done in $(( $(date +%s) - start )) s"
done
python3 scripts/compare_probes.py "$OUT" 0.0260671 "${SPACINGS[@]}"
