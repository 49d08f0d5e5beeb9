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
mkdir -p "$TMP/seeds"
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
. tests/checks/lib/fuzz_run.sh
fuzz_run fuzz_asset 20000 1 120 "$TMP/seeds"
echo "seeds: $nseeds files; 20000 runs in ${secs} s; $done_line"
echo "PASS"
