#!/usr/bin/env bash
# How the round drop's particles pair, against what acts on them: the shipped Oldroyd-B benchmark
# (cases/drop_axisymmetric.toml), the same without artificial stress and with the excess pair
# weight, and a Newtonian drop without artificial stress, round and planar, at one spacing; then
# each run's closest pair and paired share over its own spacing after t = 0.03 s, the particles shed
# and the recoil minimum (scripts/round_drop_pairing.py; docs/axisymmetric.md quotes it).
# Usage: scripts/round_drop_pairing.sh [r0]   (default 4e-4; about a minute on 2 cores; SETS_ALL:
#   KEY=VALUE pairs for every run, e.g. SETS_ALL=discretisation.smoothing=local, where OUT should differ)
set -euo pipefail
cd "$(dirname "$0")/.."
r0=${1:-4e-4}
OUT="${OUT:-target/round-pairing}/$r0"
mkdir -p "$OUT"
cargo build --release -q
variants=(
    "shipped:"
    "no-artificial-stress:artificial_stress.form=none"
    "excess-weight:artificial_stress.pair_weight=excess"
    "newtonian:model.constitutive=newtonian artificial_stress.form=none"
    "newtonian-planar:model.constitutive=newtonian artificial_stress.form=none drop.symmetry=planar discretisation.smoothing=uniform"
)
runs=()
for v in "${variants[@]}"; do
    name=${v%%:*}; sets=()
    for kv in ${SETS_ALL:-} ${v#*:}; do sets+=(--set "$kv"); done
    target/release/ptt-sph --headless cases/drop_axisymmetric.toml --no-frames --overwrite \
        --out "$OUT/$name" --set "discretisation.spacing=$r0" "${sets[@]}" > "$OUT/$name.log" 2>&1 ||
        { echo "$name failed: $OUT/$name.log"; exit 1; }
    runs+=("$OUT/$name")
done
python3 scripts/round_drop_pairing.py "${runs[@]}"
