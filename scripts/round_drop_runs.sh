# Shared by the round-drop studies (round_drop_slip.sh, round_drop_ensemble.sh); sourced, with
# BIN set. round_drop_run DIR KEY=VALUE...: one run of cases/drop_axisymmetric.toml on one thread
# into DIR, with DIR.log and its wall time in DIR.seconds; a run with a summary.json is not run
# again (resumable). in_pairs FUNCTION JOB...: FUNCTION on each job's words, two at a time.
round_drop_run() {
    local dir=$1 sets=()
    shift
    for kv in "$@"; do sets+=(--set "$kv"); done
    [ -f "$dir/summary.json" ] && return 0
    mkdir -p "$dir"
    local start=$SECONDS
    "$BIN" --headless cases/drop_axisymmetric.toml --threads 1 --no-frames --overwrite --out "$dir" \
        "${sets[@]}" > "$dir.log" 2>&1 || true
    echo $((SECONDS - start)) > "$dir.seconds"
}
in_pairs() {
    local run=$1
    shift
    local jobs=("$@")
    for ((k = 0; k < ${#jobs[@]}; k += 2)); do
        $run ${jobs[k]} &
        [ $((k + 1)) -lt ${#jobs[@]} ] && $run ${jobs[k + 1]}
        wait
    done
}
