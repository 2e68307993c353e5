#!/usr/bin/env bash
# PySPH's Poiseuille example (transport-velocity scheme, quintic kernel, support 3h) against ptt-sph's
# comparable Newtonian channel (walls at y = 0 and 1, periodic length 0.4, r0 = 1/400, h = 0.9 r0),
# measured one after the other with the same number of threads. Usage: THREADS=2 scripts/compare_pysph.sh
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS="${THREADS:-2}"
VENV="${VENV:-target/pysph-venv}"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install -q --upgrade pip
    "$VENV/bin/pip" install -q --pre pysph   # PySPH ships pre-releases only; builds from source
fi
cargo build --release -q
export OMP_NUM_THREADS="$THREADS"
# The machine is shared and its speed drifts by tens of percent over minutes, so each round measures
# PySPH and then ptt-sph back to back, and the median of the rounds' ratios is the result.
ROUNDS="${ROUNDS:-3}"
ratios=()
for round in $(seq "$ROUNDS"); do
    pysph_line=$("$VENV/bin/python" scripts/pysph_poiseuille_rate.py | grep '^code=pysph')
    ours_line=$(target/release/ptt-sph bench --only channel-newtonian --repeats 3 | grep "threads=$THREADS ")
    echo "round $round: $pysph_line"
    echo "round $round: $ours_line"
    pysph=$(echo "$pysph_line" | sed -E 's/.*particle_steps_per_s=([0-9.]+).*/\1/')
    ours=$(echo "$ours_line" | sed -E 's/.*particle_steps_per_s=([0-9.]+).*/\1/')
    ratios+=("$(python3 -c "print($ours / $pysph)")")
done
python3 -c "
import statistics, sys
r = sorted(float(x) for x in sys.argv[1:])
print('ratios ' + ' '.join(f'{x:.2f}' for x in r))
print(f'ratio ptt-sph/pysph = {statistics.median(r):.2f} (median of {len(r)} rounds) with $THREADS threads')
" "${ratios[@]}"
