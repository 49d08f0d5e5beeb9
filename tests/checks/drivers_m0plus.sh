#!/usr/bin/env bash
# drivers_m0plus.sh — the panel drivers and bus HAL (firmware/drivers) build for a
# soft-float Cortex-M0+ with the core's strict flags (`make all-builds` builds
# $B/m0plus/libfxdrivers.a with -std=c99 -Wall -Wextra -Wpedantic -Werror, so its existence
# proves the warning-free build), reference no floating-point helper, hold no mutable global
# state (no .data / .bss symbol) and use no float, double or malloc in their sources.
# A negative self-test first proves the scans catch a float helper and a global.
set -u
cd "$(dirname "$0")/../.."
B=${B:-build}
P=${ARM_PREFIX:-arm-none-eabi-}
LIB=$B/m0plus/libfxdrivers.a
PATTERN='__aeabi_[fd]|__aeabi_.*2[fd]|sf[0-9]|df[0-9]|__float|__fix|__extend|__trunc'
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0

printf 'int g;\nfloat f(float a, int b) { g = b; return a * (float)b; }\n' > "$TMP/bad.c"
"${P}gcc" -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -O2 -c "$TMP/bad.c" -o "$TMP/bad.o" || exit 1
"${P}nm" -u "$TMP/bad.o" | grep -qE "$PATTERN" || { echo "self-test: the float scan missed a helper"; exit 1; }
"${P}nm" "$TMP/bad.o" | grep -qE ' [BbDdCc] ' || { echo "self-test: the global scan missed g"; exit 1; }

if [ ! -f "$LIB" ]; then
    echo "$LIB: missing (make all-builds builds it)"
    exit 1
fi
hits=$("${P}nm" -u "$LIB" 2>/dev/null | grep -E "$PATTERN" | sort -u)
[ -n "$hits" ] && { echo "$LIB: floating-point helpers referenced: $hits"; fail=1; }
globals=$("${P}nm" "$LIB" 2>/dev/null | grep -E ' [BbDdCc] ' | sort -u)
[ -n "$globals" ] && { echo "$LIB: mutable global state: $globals"; fail=1; }
words=$(grep -rnwE 'float|double|malloc|calloc|realloc|free' firmware/drivers --include='*.[ch]' | grep -v '^\S*:[0-9]*: \*\|/\*' )
[ -n "$words" ] && { echo "firmware/drivers: $words"; fail=1; }
[ $fail = 0 ] && echo "drivers: $LIB warning-free, integer-only, no mutable globals"
exit $fail
