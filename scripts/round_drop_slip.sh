#!/usr/bin/env bash
# The round drop's events against resolution, with and without a slip length on the plate: each
# model (Oldroyd-B at Wi = 1, 2, 4; linear PTT at ε = 0.25, 0.5 and Wi = 1), each artificial-stress
# pair weight (seed, excess), at r₀ = 4e-4, 2.5e-4, 1.6e-4 m, with `walls.slip_length` 0 and 1e-3 m;
# then one table per model and slip length (scripts/round_drop_slip.py; docs/axisymmetric.md quotes
# it). Two runs at a time on one thread each: about an hour on 2 cores.
# Usage: scripts/round_drop_slip.sh [MODEL ...]   MODEL: ob1 ob2 ob4 ptt25 ptt50 (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${OUT:-target/round-slip}"
BIN="${BIN:-target/release/ptt-sph}"
[ "$BIN" = target/release/ptt-sph ] && cargo build --release -q
declare -A MODEL=(
    [ob1]=""
    [ob2]="model.we=2"
    [ob4]="model.we=4"
    [ptt25]="model.constitutive=ptt-linear model.epsilon=0.25"
    [ptt50]="model.constitutive=ptt-linear model.epsilon=0.5"
)
models=("$@")
[ $# -eq 0 ] && models=(ob1 ob2 ob4 ptt25 ptt50)
source scripts/round_drop_runs.sh
run() { # model weight slip r0
    # shellcheck disable=SC2086  # a model's sets are words
    round_drop_run "$OUT/$1/$2/slip$3/$4" ${MODEL[$1]} artificial_stress.pair_weight="$2" \
        walls.slip_length="$3" discretisation.spacing="$4"
}
jobs=()
for r0 in 4e-4 2.5e-4 1.6e-4; do
    for m in "${models[@]}"; do
        for w in seed excess; do
            for l in 0 1e-3; do jobs+=("$m $w $l $r0"); done
        done
    done
done
in_pairs run "${jobs[@]}"
python3 scripts/round_drop_slip.py "$OUT" "${models[@]}"
