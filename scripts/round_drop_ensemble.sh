#!/usr/bin/env bash
# The round drop's events as ensemble means. One run's recoil minimum is chaotic (a 1e-10 m change of
# the starting height moves it by up to 4 %), so each cell here is the mean of MEMBERS runs whose
# drop starts k·1e-10 m higher (k = 0 … MEMBERS−1, k = 0 the case as shipped); then tables of the
# means, their standard errors and the changes between them (scripts/round_drop_ensemble.py;
# docs/axisymmetric.md quotes them). Two runs at a time on one thread each; resumable.
# Usage: scripts/round_drop_ensemble.sh convergence MODEL ...   MODEL: ob1 ob2 ob4 ptt25 ptt50,
#          at each r0 of R0S (default 4e-4 2.5e-4 1.6e-4 m)
#        scripts/round_drop_ensemble.sh sensitivity WI ...      Oldroyd-B at Wi, r0 = 2e-4 m: the
#          shipped settings, the artificial stress's coefficient halved, its pair weight switched
#          (excess; the variant seed switches back where SETS_ALL sets excess), the artificial
#          viscosity halved and off, no artificial stress, a slip length of 1 mm (and the variant
#          diffusion: fluid.density_diffusion=0.1)
#        (MEMBERS=4, R0S, VARIANTS, OUT=target/round-ensemble, BIN=target/release/ptt-sph,
#         SETS_ALL: KEY=VALUE pairs for every run, e.g. discretisation.smoothing=uniform)
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { sed -n '7,16s/^# \{0,1\}//p' "$0" >&2; exit 2; }
[ $# -ge 2 ] || usage
case $1 in convergence | sensitivity) ;; *) usage ;; esac
study=$1
shift
OUT="${OUT:-target/round-ensemble}"
BIN="${BIN:-target/release/ptt-sph}"
MEMBERS="${MEMBERS:-4}"
R0S="${R0S:-4e-4 2.5e-4 1.6e-4}"
VARIANTS="${VARIANTS:-shipped coefficient_half excess alpha_half alpha_zero none slip}"
[ "$BIN" = target/release/ptt-sph ] && cargo build --release -q
declare -A SETS=(
    [ob1]="" [ob2]="model.we=2" [ob4]="model.we=4"
    [ptt25]="model.constitutive=ptt-linear model.epsilon=0.25"
    [ptt50]="model.constitutive=ptt-linear model.epsilon=0.5"
    [shipped]="" [coefficient_half]="artificial_stress.coefficient=0.3"
    [excess]="artificial_stress.pair_weight=excess" [seed]="artificial_stress.pair_weight=seed"
    [alpha_half]="fluid.artificial_viscosity=0.05"
    [alpha_zero]="fluid.artificial_viscosity=0" [none]="artificial_stress.form=none"
    [slip]="walls.slip_length=1e-3" [diffusion]="fluid.density_diffusion=0.1"
)
source scripts/round_drop_runs.sh
run() { # directory member KEY=VALUE...
    local dir=$1 k=$2
    shift 2
    round_drop_run "$dir/$k" "drop.centre=[0.0, 0.040000000$k]" ${SETS_ALL:-} "$@"
}
jobs=()
for name in "$@"; do
    if [ "$study" = convergence ]; then
        for r0 in $R0S; do
            for ((k = 0; k < MEMBERS; k++)); do
                jobs+=("$OUT/convergence/$name/$r0 $k discretisation.spacing=$r0 ${SETS[$name]}")
            done
        done
    else
        for v in $VARIANTS; do
            for ((k = 0; k < MEMBERS; k++)); do
                jobs+=("$OUT/sensitivity/wi$name/$v $k model.we=$name ${SETS[$v]}")
            done
        done
    fi
done
in_pairs run "${jobs[@]}"
python3 scripts/round_drop_ensemble.py "$OUT" "$study" "$@"
