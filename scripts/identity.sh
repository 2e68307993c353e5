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
run() { name=$1; th=$2; shift 2; "$BIN" --headless --threads "$th" --no-frames --overwrite --out "$OUT/$name.t$th" "$@" > "$OUT/$name.t$th.log" 2>&1; }
for th in 1 2; do
  run poiseuille_newtonian "$th" poiseuille_newtonian --end-time 0.3 &
  run poiseuille_oldroyd_b "$th" poiseuille_oldroyd_b --end-time 0.3
  wait
  run poiseuille_ptt "$th" poiseuille_ptt --end-time 0.6 &
  run pipe_newtonian "$th" pipe_newtonian --end-time 0.3
  wait
  run pipe_oldroyd_b "$th" pipe_oldroyd_b --end-time 0.3 &
  run pipe_ptt "$th" pipe_ptt --end-time 0.6
  wait
  run drop_ptt "$th" drop_ptt --set discretisation.spacing=5e-4 --end-time 0.034 &
  run drop_newtonian "$th" drop_newtonian --set discretisation.spacing=8e-4 --end-time 0.034
  wait
  run drop_ptt_impact "$th" drop_ptt_impact --set discretisation.spacing=4e-4 --end-time 0.004 &
  run drop_axisymmetric "$th" drop_axisymmetric --set discretisation.spacing=5e-4 --end-time 0.034
  wait
  run poiseuille_giesekus "$th" poiseuille_giesekus --end-time 0.3 &
  run poiseuille_fene_p "$th" poiseuille_fene_p --end-time 0.3
  wait
  run poiseuille_carreau "$th" poiseuille_carreau --end-time 0.3 &
  run pipe_fene_p "$th" pipe_fene_p --end-time 0.3
  wait
  run drop_giesekus "$th" drop_giesekus --set discretisation.spacing=8e-4 --end-time 0.034 &
  run drop_fene_p "$th" drop_fene_p --set discretisation.spacing=8e-4 --end-time 0.034
  wait
done
"$BIN" --headless drop_axisymmetric --set discretisation.spacing=8e-4 --end-time 0.03 --frame-interval 0.005 \
  --vtk --animate --overwrite --out "$OUT/files_round" --stop-at 0.029 > "$OUT/files_round.log" 2>&1
"$BIN" --headless poiseuille_ptt --end-time 0.2 --frame-interval 0.1 --vtk --overwrite --out "$OUT/files_channel" \
  --field tau_xy > "$OUT/files_channel.log" 2>&1
cd "$OUT" && find . -type f \( -name '*.csv' -o -name '*.png' -o -name '*.vtp' -o -name '*.pvd' -o -name '*.bin' \) \
  | sort | xargs sha256sum > hashes.txt
echo "$(wc -l < hashes.txt) files hashed in $OUT/hashes.txt"
