#!/usr/bin/env bash
# raster_fuzz.sh — fuzzes the rasteriser and the vertex stage (tests/fuzz/fuzz_raster.c) for
# a fixed, seeded number of inputs from the seed corpus that fixel-raster-seeds writes (every
# target format, texture format, wrap, filter, texenv, persp_step, the draw calls, bin
# arenas ample and too small), after replaying the committed regression inputs (inputs that
# once found a bug: tests/fuzz/raster_regress/). Each input is drawn full-frame,
# in bands and in bin mode; the frames must be byte-identical and the guard bytes around
# every caller buffer intact, under ASan + UBSan. RASTER_FUZZ_RUNS overrides the 1500 runs.
# Then a third as many runs of the same target on the core's ARMv6-M arithmetic
# (fuzz_raster_halves: the products of 16-bit halves and no divide instruction, as the
# Cortex-M0+ computes them: FUZZ_HALVES_FLAGS in mk/fuzz.mk).
# First a self-test: the variant with a planted write one byte past a colour band must be
# reported by the guard check.
# Fails if clang's libFuzzer is missing (the bootstrap installs clang + libclang-rt-14-dev),
# if the fuzzer finds a crash, sanitizer report or failed check, or if it did not run.
set -u
cd "$(dirname "$0")/../.."
B=${B:-build}
RUNS=${RASTER_FUZZ_RUNS:-1500}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

if ! make --no-print-directory B="$B" "$B/fuzz/fuzz_raster" "$B/fuzz/fuzz_raster_selftest" \
        "$B/fuzz/fuzz_raster_halves" "$B/bin/fixel-raster-seeds" > "$TMP/build.log" 2>&1; then
    echo "FAIL: cannot build the raster libFuzzer target (clang -fsanitize=fuzzer: packages clang, libclang-rt-14-dev):"
    tail -20 "$TMP/build.log" | sed 's/^/    /'
    exit 1
fi
mkdir -p "$TMP/seeds"
"$B/bin/fixel-raster-seeds" "$TMP/seeds" || { echo "FAIL: fixel-raster-seeds"; exit 1; }
nseeds=$(ls "$TMP/seeds" | wc -l)
if [ "$nseeds" -lt 100 ]; then
    echo "FAIL: only $nseeds seed files"
    exit 1
fi
# Self-test: the planted write must be caught on the first seed.
if timeout 60 "$B/fuzz/fuzz_raster_selftest" -runs=1 -artifact_prefix="$TMP/" \
        "$TMP/seeds/seed_000.bin" > "$TMP/selftest.log" 2>&1 ||
   ! grep -q "CHECK FAILED: run A:full: colour band 0 ([0-9]* bytes): guard byte 0 past the end overwritten" \
        "$TMP/selftest.log"; then
    echo "FAIL: the self-test fuzzer (a planted write past a colour band) was not caught"
    tail -10 "$TMP/selftest.log" | sed 's/^/    /'
    exit 1
fi
echo "self-test: a planted write one byte past a colour band is reported by the guard check, as it should be"
# Regression inputs (inputs that once found a bug): each must pass.
nregress=0
if [ -d tests/fuzz/raster_regress ] && ls tests/fuzz/raster_regress/*.bin > /dev/null 2>&1; then
    nregress=$(ls tests/fuzz/raster_regress/*.bin | wc -l)
    if ! timeout 120 "$B/fuzz/fuzz_raster" -runs=1 tests/fuzz/raster_regress/*.bin > "$TMP/regress.log" 2>&1; then
        echo "FAIL: a regression input of tests/fuzz/raster_regress/ fails:"
        grep -E "Running|CHECK FAILED|runtime error|ERROR" "$TMP/regress.log" | head -20 | sed 's/^/    /'
        exit 1
    fi
fi
. tests/checks/lib/fuzz_run.sh
fuzz_run fuzz_raster "$RUNS" 1 300 "$TMP/seeds" tests/fuzz/raster_regress
echo "seeds: $nseeds files, $nregress regression inputs; $RUNS runs in ${secs} s; $done_line"
# The ARMv6-M arithmetic: a third as many runs.
fuzz_run fuzz_raster_halves $(( RUNS / 3 )) 2 300 "$TMP/seeds" tests/fuzz/raster_regress
echo "ARMv6-M arithmetic (fuzz_raster_halves): $(( RUNS / 3 )) runs in ${secs} s; $done_line"
echo "PASS"
