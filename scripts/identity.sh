#!/usr/bin/env bash
# The output of a ptt-sph binary, to compare two builds for a restructuring that must change no
# number: short runs of every shipped case with 1 and 2 threads (probes.csv, profiles.csv), and
# frames, VTK, an animation and a --stop-at checkpoint of a round drop and a channel; then the
# SHA-256 of every file in OUT/hashes.txt (about 25 s on 2 cores).
# Usage: scripts/identity.sh BIN OUT            e.g. compare two builds:
#   scripts/identity.sh old/ptt-sph /tmp/a; scripts/identity.sh target/release/ptt-sph /tmp/b
#   diff /tmp/a/hashes.txt /tmp/b/hashes.txt && echo identical
set -u
BIN=$1; OUT=$2; rm -rf "$OUT"; mkdir -p "$OUT"
# Each run: a built-in case and its arguments; the output folder is the case's name.
runs=(
  "poiseuille_newtonian --end-time 0.3"
  "poiseuille_oldroyd_b --end-time 0.3"
  "poiseuille_ptt --end-time 0.6"
  "poiseuille_giesekus --end-time 0.3"
  "poiseuille_fene_p --end-time 0.3"
  "poiseuille_carreau --end-time 0.3"
  "pipe_newtonian --end-time 0.3"
  "pipe_oldroyd_b --end-time 0.3"
  "pipe_ptt --end-time 0.6"
  "pipe_fene_p --end-time 0.3"
  "drop_ptt --set discretisation.spacing=5e-4 --end-time 0.034"
  "drop_newtonian --set discretisation.spacing=8e-4 --end-time 0.034"
  "drop_ptt_impact --set discretisation.spacing=4e-4 --end-time 0.004"
  "drop_axisymmetric --set discretisation.spacing=5e-4 --end-time 0.034"
  "drop_giesekus --set discretisation.spacing=8e-4 --end-time 0.034"
  "drop_fene_p --set discretisation.spacing=8e-4 --end-time 0.034"
)
run() { th=$1; name=$2; shift; "$BIN" --headless --threads "$th" --no-frames --overwrite --out "$OUT/$name.t$th" "$@" > "$OUT/$name.t$th.log" 2>&1; }
for th in 1 2; do
  # Two runs at a time.
  for ((k = 0; k < ${#runs[@]}; k += 2)); do
    run "$th" ${runs[k]} &
    run "$th" ${runs[k + 1]}
    wait
  done
done
"$BIN" --headless drop_axisymmetric --set discretisation.spacing=8e-4 --end-time 0.03 --frame-interval 0.005 \
  --vtk --animate --overwrite --out "$OUT/files_round" --stop-at 0.029 > "$OUT/files_round.log" 2>&1
"$BIN" --headless poiseuille_ptt --end-time 0.2 --frame-interval 0.1 --vtk --overwrite --out "$OUT/files_channel" \
  --field tau_xy > "$OUT/files_channel.log" 2>&1
cd "$OUT" && find . -type f \( -name '*.csv' -o -name '*.png' -o -name '*.vtp' -o -name '*.pvd' -o -name '*.bin' \) \
  | sort | xargs sha256sum > hashes.txt
echo "$(wc -l < hashes.txt) files hashed in $OUT/hashes.txt"
