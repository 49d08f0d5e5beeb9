#!/usr/bin/env bash
# asset_fuzz.sh — fuzzes fx_asset_open (tests/fuzz/fuzz_asset.c) for a fixed 20000 inputs
# from the seed corpus that the loader tests' builder writes (fixel-asset-seeds).
# Fails if clang's libFuzzer is missing (the bootstrap installs clang + libclang-rt-14-dev),
# if the fuzzer finds a crash, leak, sanitizer report or broken promise, or if it did not run.
set -u
cd "$(dirname "$0")/../.."
B=${B:-build}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

if ! make --no-print-directory B="$B" "$B/fuzz/fuzz_asset" "$B/fuzz/fuzz_asset_selftest" \
        "$B/bin/fixel-asset-seeds" > "$TMP/build.log" 2>&1; then
    echo "FAIL: cannot build the libFuzzer target (clang -fsanitize=fuzzer: packages clang, libclang-rt-14-dev):"
    tail -20 "$TMP/build.log" | sed 's/^/    /'
    exit 1
fi
mkdir -p "$TMP/seeds" "$TMP/corpus"
"$B/bin/fixel-asset-seeds" "$TMP/seeds" || { echo "FAIL: fixel-asset-seeds"; exit 1; }
nseeds=$(ls "$TMP/seeds" | wc -l)
if [ "$nseeds" -lt 5 ]; then
    echo "FAIL: only $nseeds seed files"
    exit 1
fi
# Self-test: the variant with a planted read past the buffer must be caught on the seeds.
mkdir -p "$TMP/selftest"
if timeout 60 "$B/fuzz/fuzz_asset_selftest" -runs=100 -artifact_prefix="$TMP/selftest/" \
        "$TMP/seeds"/*.fxa > "$TMP/selftest.log" 2>&1 ||
   ! grep -q "heap-buffer-overflow" "$TMP/selftest.log"; then
    echo "FAIL: the self-test fuzzer (planted out-of-bounds read) was not caught"
    tail -10 "$TMP/selftest.log" | sed 's/^/    /'
    exit 1
fi
echo "self-test: a planted out-of-bounds read is reported (heap-buffer-overflow), as it should be"
start=$(date +%s)
if ! timeout 120 "$B/fuzz/fuzz_asset" -runs=20000 -seed=1 -max_len=4096 -artifact_prefix="$TMP/" \
        "$TMP/corpus" "$TMP/seeds" > "$TMP/fuzz.log" 2>&1; then
    echo "FAIL: the fuzzer stopped with an error:"
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$TMP/fuzz.log" | head -20 | sed 's/^/    /'
    tail -30 "$TMP/fuzz.log" | sed 's/^/    /'
    exit 1
fi
secs=$(( $(date +%s) - start ))
done_line=$(grep -E "^#[0-9]+.*DONE" "$TMP/fuzz.log" | tail -1)
if [ -z "$done_line" ]; then
    echo "FAIL: the fuzzer did not report completing its runs"
    tail -20 "$TMP/fuzz.log" | sed 's/^/    /'
    exit 1
fi
echo "seeds: $nseeds files; 20000 runs in ${secs} s; $done_line"
echo "PASS"
