# fuzz_run.sh — sourced by the fuzz checks (asset_fuzz.sh, raster_fuzz.sh), not run itself.
# fuzz_run NAME RUNS SEED TIMEOUT DIR...: runs $B/fuzz/NAME for RUNS seeded inputs (its own
# corpus $TMP/corpus-NAME, then the DIRs), log $TMP/NAME.log; exits the check with FAIL on
# an error, a crash, a sanitizer report or runs not completed; else sets done_line (its
# DONE line) and secs. Needs B and TMP.
fuzz_run() {
    local name=$1 runs=$2 seed=$3 limit=$4 start
    shift 4
    mkdir -p "$TMP/corpus-$name"
    start=$(date +%s)
    if ! timeout "$limit" "$B/fuzz/$name" -runs="$runs" -seed="$seed" -max_len=4096 -artifact_prefix="$TMP/$name-" \
            "$TMP/corpus-$name" "$@" > "$TMP/$name.log" 2>&1; then
        echo "FAIL: $name stopped with an error:"
        grep -E "CHECK FAILED|ERROR|SUMMARY|runtime error|Test unit written" "$TMP/$name.log" | head -20 | sed 's/^/    /'
        tail -30 "$TMP/$name.log" | sed 's/^/    /'
        exit 1
    fi
    secs=$(( $(date +%s) - start ))
    done_line=$(grep -E "^#[0-9]+.*DONE" "$TMP/$name.log" | tail -1)
    if [ -z "$done_line" ]; then
        echo "FAIL: $name did not report completing its runs"
        tail -20 "$TMP/$name.log" | sed 's/^/    /'
        exit 1
    fi
}
