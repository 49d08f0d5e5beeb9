#!/usr/bin/env bash
# core_m0plus_softfloat.sh — the core is integer-only on a soft-float Cortex-M0+.
#
# 1. $B/m0plus/libfixel.a exists. `make all-builds` compiles it with
#    -std=c99 -Wall -Wextra -Wpedantic -Werror, so its existence proves the warning-free build.
# 2. No object in it references a floating-point helper (arm-none-eabi-nm -u).
# 3. A soft-float M0+ program that uses the maths (and forces in every global function of
#    the library), linked with --gc-sections, contains none either (its symbol table).
# 4. firmware/core has no floating-point type names and no <math.h>.
# 5. Its only external references are memcpy, memset, memcmp and libgcc helpers (README).
# 6. No 64-bit divide helper (__aeabi_ldivmod, __aeabi_uldivmod, __udivmoddi4...) in the
#    M0+ and M4F libraries or the linked program: the core divides 64-bit values itself
#    (math/fx_arith.h, fx__udiv64), which saves about 1 KB of every Cortex-M link.
# A negative self-test first proves the scan catches a helper: a scratch file with a
# floating-point operation, compiled the same way in a temp dir, must be flagged.
set -u
cd "$(dirname "$0")/../.."
B=${B:-build}
P=${ARM_PREFIX:-arm-none-eabi-}
CC=${P}gcc
NM=${P}nm
AR=${P}ar
FLAGS="-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -O2 -ffunction-sections -fdata-sections"
LIB=$B/m0plus/libfixel.a
# __aeabi_fadd/__aeabi_dmul..., __aeabi_i2f/__aeabi_l2d..., __addsf3/__muldf3...,
# __floatsisf, __fixsfsi, __extendsfdf2, __truncdfsf2 and kin.
PATTERN='__aeabi_[fd]|__aeabi_.*2[fd]|sf[0-9]|df[0-9]|__float|__fix|__extend|__trunc'
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0

# scan_symbols LABEL < symbol names: prints the hits, returns 1 if any.
scan_symbols() {
    local hits
    hits=$(grep -E "$PATTERN" | sort -u)
    if [ -n "$hits" ]; then
        echo "$1: floating-point helpers referenced:"
        echo "$hits" | sed 's/^/    /'
        return 1
    fi
    return 0
}

# --- negative self-test: the scan must catch a real soft-float helper ---------------------
cat > "$TMP/scratch.c" <<'SRC'
int scratch(int a, int b) { return (int)((float)a / (float)b * 1.5f); }
SRC
$CC $FLAGS -c "$TMP/scratch.c" -o "$TMP/scratch.o" || { echo "FAIL: cannot compile the self-test"; exit 1; }
if $NM -u "$TMP/scratch.o" | awk '{print $NF}' | scan_symbols "self-test (expected to be caught)"; then
    echo "FAIL: the scan did not catch a floating-point helper in the self-test object"
    exit 1
fi
printf 'int scratch(int, int);\nvolatile int r;\nint main(void) { r = scratch(r, 3); return 0; }\n' > "$TMP/smain.c"
$CC $FLAGS --specs=nosys.specs -Wl,--gc-sections "$TMP/smain.c" "$TMP/scratch.o" -o "$TMP/scratch.elf" ||
    { echo "FAIL: cannot link the self-test"; exit 1; }
if $NM "$TMP/scratch.elf" | awk '{print $NF}' | scan_symbols "self-test link (expected)" > /dev/null; then
    echo "FAIL: the scan did not catch a floating-point helper in the self-test ELF"
    exit 1
fi
echo "self-test: the scan catches floating-point helpers in an object and in a linked ELF (as it should)"

# --- 1. the library ---------------------------------------------------------------------
if [ ! -f "$LIB" ]; then
    echo "FAIL: $LIB missing (run make B=$B all-builds: it builds the M0+ core with -Werror)"
    exit 1
fi
nobj=$($AR t "$LIB" | wc -l)
echo "library: $LIB ($nobj objects, built with -Werror for cortex-m0plus soft-float)"

# --- 2. undefined symbols of every object -----------------------------------------------
if ! $NM -u "$LIB" | awk 'NF {print $NF}' | grep -v ':$' | scan_symbols "$LIB"; then
    $NM -A -u "$LIB" | grep -E "$PATTERN" | sed 's/^/    /'
    fail=1
else
    echo "library objects: no floating-point helper referenced"
fi

# --- 3. a linked soft-float program -----------------------------------------------------
cat > "$TMP/prog.c" <<'SRC'
#include "fixel/fixel.h"
volatile fx32 sink;
int main(void)
{
    fx_mat4 p, v, m, mvp, inv;
    fx_quat a, b, q;
    fx_vec3 n;
    fx_vec4 c;
    fx_viewport vp = {0, 0, 240, 240};
    fx32 s, co;
    fx_mat4_perspective(&p, FX_Q(11, 10), FX_ONE, FX_Q(1, 10), FX_INT(100));
    fx_mat4_look_at(&v, fx_vec3_make(FX_INT(3), FX_INT(2), FX_INT(5)), fx_vec3_make(0, 0, 0),
                    fx_vec3_make(0, FX_ONE, 0));
    a = fx_quat_from_axis_angle(fx_vec3_make(FX_ONE, FX_ONE, 0), sink);
    b = fx_quat_from_axis_angle(fx_vec3_make(0, FX_ONE, FX_ONE), FX_INT(2));
    q = fx_quat_slerp(a, b, FX_HALF);
    fx_quat_to_mat4(&m, fx_quat_nlerp(q, b, sink));
    fx_mat4_mvp(&mvp, &p, &v, &m);
    fx_mat4_inverse(&inv, &mvp);
    c = fx_mat4_mul_vec4(&inv, fx_vec4_make(sink, FX_ONE, FX_HALF, FX_ONE));
    n = fx_viewport_apply(&vp, fx_perspective_divide(c));
    fx_sincos(sink, &s, &co);
    sink = n.x + n.y + fx_div(s, co) + fx_recip(sink) + fx_sqrt(sink) + fx_rsqrt(sink) +
           fx_atan2(s, co) + fx_acos(sink) + fx_vec3_length(fx_vec3_normalize(n));
    return 0;
}
SRC
# Every global function of the library is forced in too, so the whole core is covered.
forced=$($NM -g --defined-only "$LIB" | awk '$2 == "T" {printf " -Wl,--undefined=%s", $3}')
if ! $CC $FLAGS -std=c99 -Ifirmware/core/include --specs=nosys.specs -Wl,--gc-sections \
        $forced "$TMP/prog.c" "$LIB" -o "$TMP/prog.elf" 2> "$TMP/link.log"; then
    echo "FAIL: the soft-float M0+ program does not link:"
    sed 's/^/    /' "$TMP/link.log"
    exit 1
fi
nsyms=$($NM "$TMP/prog.elf" | wc -l)
if ! $NM "$TMP/prog.elf" | awk '{print $NF}' | scan_symbols "linked program"; then
    fail=1
else
    echo "linked program: $nsyms symbols (maths + $(echo "$forced" | wc -w) forced library functions), no floating-point helper"
fi
${P}size "$TMP/prog.elf" | sed 's/^/    /'

# --- 4. no floating-point types or <math.h> in the core sources ----------------------------
words=$(grep -rnwE 'float|double|_Complex' firmware/core --include='*.[ch]' --include='*.inc' || true)
mathh=$(grep -rnE '#[[:space:]]*include[[:space:]]*<(math|tgmath|complex|fenv)\.h>' firmware/core || true)
if [ -n "$words$mathh" ]; then
    echo "firmware/core must not name floating-point types or include <math.h>:"
    printf '%s\n%s\n' "$words" "$mathh" | grep -v '^$' | sed 's/^/    /'
    fail=1
else
    echo "firmware/core sources: no floating-point type names, no <math.h>"
fi

# --- 5. what the core needs from outside (README: libc's memcpy, memset, memcmp; libgcc) ---
ext=$($NM -u "$LIB" | awk 'NF {print $NF}' | grep -v ':$' | sort -u | grep -v '^fx_\|^fx__' || true)
other=$(printf '%s\n' "$ext" | grep -v -E '^(memcpy|memset|memcmp|__aeabi_[a-z0-9]+|__gnu_thumb1_case_[a-z]+)$' | grep -v '^$' || true)
if [ -n "$other" ]; then
    echo "the core references symbols beyond memcpy, memset, memcmp and libgcc's helpers (README):"
    echo "$other" | sed 's/^/    /'
    fail=1
else
    echo "library: external references only memcpy, memset, memcmp and libgcc helpers ($(printf '%s\n' "$ext" | grep -c .) symbols)"
fi

# --- 6. no 64-bit divide helper ------------------------------------------------------------
DIV64='__aeabi_u?ldivmod|__(u|)(div|mod)di3|__u?divmoddi4|__gnu_ldivmod_helper'
printf 'long long d(long long a, long long b) { return a / b; }\n' > "$TMP/div.c"
$CC $FLAGS -c "$TMP/div.c" -o "$TMP/div.o" || { echo "FAIL: cannot compile the divide self-test"; exit 1; }
if ! $NM -u "$TMP/div.o" | grep -qE "$DIV64"; then
    echo "FAIL: the scan did not catch the 64-bit divide helper of the self-test object"
    exit 1
fi
div_hits=""
for lib in "$LIB" "$B/m4f/libfixel.a"; do
    [ -f "$lib" ] || continue
    h=$($NM -A -u "$lib" | grep -E "$DIV64" || true)
    [ -n "$h" ] && div_hits="$div_hits$h"$'\n'
done
h=$($NM "$TMP/prog.elf" | grep -E "$DIV64" || true)
[ -n "$h" ] && div_hits="$div_hits linked program: $h"
if [ -n "$div_hits" ]; then
    echo "64-bit divide helpers referenced (the core has its own, fx__udiv64):"
    printf '%s\n' "$div_hits" | grep -v '^$' | sed 's/^/    /'
    fail=1
else
    echo "no 64-bit divide helper in the M0+ or M4F library or the linked program (self-test: caught in a scratch object)"
fi

if [ $fail -ne 0 ]; then
    echo "FAIL"
    exit 1
fi
echo "PASS"
