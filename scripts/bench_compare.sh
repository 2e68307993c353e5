#!/usr/bin/env bash
# Speed of two or more ptt-sph binaries on one bench case, as ratios in one run: each round runs
# `BIN bench --only CASE --repeats 3` in a fresh process for every binary in turn, then the median
# over the rounds of each binary's particle-steps/s over the first binary's, for 1 and 2 threads.
# Builds older than the built-in cases read cases/ from the working folder: BIN@FOLDER runs BIN in
# FOLDER (e.g. an old commit's `git archive C cases | tar -x -C FOLDER`).
# Usage: scripts/bench_compare.sh CASE ROUNDS BASE_BIN[@FOLDER] NEW_BIN[@FOLDER] ...
#   e.g. scripts/bench_compare.sh channel-newtonian 7 /tmp/old/ptt-sph target/release/ptt-sph
set -euo pipefail
case=$1; rounds=$2; shift 2
raw=$(mktemp)
for r in $(seq "$rounds"); do
    for spec in "$@"; do
        bin=${spec%@*}; dir=.; [[ $spec == *@* ]] && dir=${spec#*@}
        bin=$(realpath "$bin")
        (cd "$dir" && "$bin" bench --only "$case" --repeats 3 2>/dev/null) | grep "^case=$case " | sed "s|^|$r $spec |" >> "$raw"
    done
done
python3 - "$raw" "$@" <<'PY'
import statistics, sys
raw, names = sys.argv[1], sys.argv[2:]
rate = {}
for line in open(raw):
    r, name, *kv = line.split()
    kv = dict(x.split("=", 1) for x in kv if "=" in x)
    rate[(r, name, kv["threads"])] = float(kv["particle_steps_per_s"])
rounds = sorted({k[0] for k in rate})
for name in names[1:]:
    for t in ("1", "2"):
        ratios = [rate[(r, name, t)] / rate[(r, names[0], t)] for r in rounds
                  if (r, name, t) in rate and (r, names[0], t) in rate]
        if ratios:
            print(f"{name} / {names[0]} threads={t} median={statistics.median(ratios):.4f} "
                  f"rounds={' '.join(f'{x:.3f}' for x in ratios)}")
PY
rm -f "$raw"
