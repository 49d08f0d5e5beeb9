/*
 * fx_config.h — every build-time switch of the core and every test of the target
 * architecture, in one place. Define a switch to 0 on the compiler command line to leave
 * that part out (`make bench` lists what each costs in code size).
 *
 *   FX_CONFIG_SPECIALISED  the span loops specialised for the bench scenes' states (RGB565,
 *                          Gouraud, depth LEQUAL; textured: RGB565 texel, nearest, repeat,
 *                          modulate, perspective-correct); without them every state is drawn
 *                          by the generic loops, with the same pixels            default 1
 *   FX_CONFIG_RGB565_BE    the big-endian RGB565 specialised loops (SPI panels take
 *                          big-endian pixels)                                   default 1
 *   FX_CONFIG_GENERIC      the generic loops: every state the specialised loops do not
 *                          cover (other formats, depth functions, blending, dithering,
 *                          perspective colour, w-buffer, other texture formats and filters).
 *                          Without them such a state draws nothing and fx_set_state() (or
 *                          fx_bind_texture()) returns FX_ERR_FORMAT: no state is ever drawn
 *                          by a loop made for another one                        default 1
 *   FX_CONFIG_PERSPECTIVE  perspective-correct colour and the w-buffer           default 1
 *   FX_CONFIG_TEXTURE      texturing (fx_texture.h)                             default 1
 *   FX_CONFIG_BIN          bin mode (without it a bin arena is ignored: picture loop)
 *                                                                               default 1
 *   FX_CONFIG_LINES        fx_raster_line / fx_raster_point (without: no-ops)   default 1
 *   FX_CONFIG_FAST_PATHS   the fast forms beside the general ones, which give the same
 *                          bits for less work: the set-up's planes (32-bit cross products,
 *                          one-product gradients), indexed triangle lists assembled from the
 *                          cache inline, the buffer fill's block stores, ARMv6-M's leading-
 *                          zero table and edge starts without a divide, and, when the
 *                          switches FX_CONFIG_PERSPECTIVE and FX_CONFIG_TEXTURE are 0 too,
 *                          the reciprocals' 512-byte table of first guesses.
 *                          Without them only the general forms: the same pixels, smaller,
 *                          slower                                               default 1
 *   FX_CONFIG_FAST_TRANSFORM  the vertex transform's and projection's fast form (32-bit
 *                          words for coordinates in range, the same bits); without it every
 *                          vertex takes the general form: smaller, the vertex stage several
 *                          times slower                                         default 1
 *
 * Architecture tests (derived, not switches):
 *   FX_ARCH_ARMV6M     ARMv6-M (Cortex-M0/M0+/M1): no 32x32->64 multiply, no divide, so
 *                      the core's 64-bit products are composed of 16-bit pieces inline and
 *                      reciprocals come from a table and Newton steps
 *   FX_ARCH_ARMV7M     ARMv7-M / ARMv8-M Mainline (Cortex-M3/M4/M7/M33): Thumb-2 with 13
 *                      usable registers; the untextured span loops walk their edges ahead
 *                      of the spans there (span/fx_span_body.h)
 *   FX_MUL_HALVES      64-bit products composed of 16-bit halves (ARMv6-M; a host test
 *                      defines FX_MUL64_HALVES to run that code)
 *   FX_HAVE_DIV64      a 64-by-32-bit divide instruction worth using (x86-64, AArch64)
 *   FX_HAVE_DIV32      a 32-bit divide instruction (x86, AArch64, ARMv7-M and later)
 *   FX_HAVE_INT128     the compiler has a 128-bit integer type
 *   FX_ASM_THUMB2      inline assembly for Thumb-2 M-profile cores (ARMv7-M: Cortex-M3/M4/
 *                      M7), FX_ASM_THUMB1 for ARMv6-M: the store-multiple loop of the
 *                      buffer fill (fx__fill16). GNU C only; FX_NO_ASM defined takes the
 *                      portable C beside it (tests/checks/core_fast_paths_qemu.sh runs both)
 *   FX_HAVE_VEC16      16-byte vector stores (GNU vector types) the target does in one
 *                      instruction: SSE2 (x86-64), NEON (AArch64)
 *   FX_HAVE_SSE2       SSE2 intrinsics (x86-64), FX_HAVE_SIMD32 the ARMv7E-M DSP ones
 *                      (Cortex-M4/M7, arm_acle.h): the index check (vertex/fx_indices.c).
 *                      FX_NO_ASM leaves these out too
 *   FX_HAVE_X86_ASM    x86-64 with GNU inline assembly (not with FX_NO_ASM): the span
 *                      loops pack RGB565 with two funnel shifts (shld)
 * Every core gives the same bits: an arithmetic primitive is defined as an exact function
 * (for example floor(2^63 / d)) and only its implementation depends on the architecture.
 */
#ifndef FIXEL_FX_CONFIG_H
#define FIXEL_FX_CONFIG_H

#ifndef FX_CONFIG_SPECIALISED
#define FX_CONFIG_SPECIALISED 1
#endif
#ifndef FX_CONFIG_RGB565_BE
#define FX_CONFIG_RGB565_BE 1
#endif
#ifndef FX_CONFIG_GENERIC
#define FX_CONFIG_GENERIC 1
#endif
#ifndef FX_CONFIG_PERSPECTIVE
#define FX_CONFIG_PERSPECTIVE 1
#endif
#ifndef FX_CONFIG_TEXTURE
#define FX_CONFIG_TEXTURE 1
#endif
#ifndef FX_CONFIG_BIN
#define FX_CONFIG_BIN 1
#endif
#ifndef FX_CONFIG_LINES
#define FX_CONFIG_LINES 1
#endif
#ifndef FX_CONFIG_FAST_PATHS
#define FX_CONFIG_FAST_PATHS 1
#endif
#ifndef FX_CONFIG_FAST_TRANSFORM
#define FX_CONFIG_FAST_TRANSFORM 1
#endif

#if defined(__ARM_ARCH_6M__) || (defined(__ARM_ARCH) && __ARM_ARCH == 6 && defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M')
#define FX_ARCH_ARMV6M 1
#else
#define FX_ARCH_ARMV6M 0
#endif

#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__) || defined(__ARM_ARCH_8M_MAIN__)
#define FX_ARCH_ARMV7M 1
#else
#define FX_ARCH_ARMV7M 0
#endif

/* 64-bit products from 16-bit halves: on ARMv6-M, or on a host to test that code. */
#if FX_ARCH_ARMV6M || defined(FX_MUL64_HALVES)
#define FX_MUL_HALVES 1
#else
#define FX_MUL_HALVES 0
#endif

#if !defined(FX_HAVE_DIV64) /* a host test may define it 0 to run the table path */
#if defined(__x86_64__) || defined(__aarch64__)
#define FX_HAVE_DIV64 1
#else
#define FX_HAVE_DIV64 0
#endif
#endif

#if !defined(FX_HAVE_DIV32) /* likewise */
#if defined(__x86_64__) || defined(__aarch64__) || defined(__i386__) || defined(__ARM_FEATURE_IDIV)
#define FX_HAVE_DIV32 1
#else
#define FX_HAVE_DIV32 0
#endif
#endif

/* GNU inline assembly for x86-64 (a few span-loop instructions, beside the C they
 * replace); FX_NO_ASM selects the C everywhere. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(FX_NO_ASM)
#define FX_HAVE_X86_ASM 1
#else
#define FX_HAVE_X86_ASM 0
#endif

#if defined(__SIZEOF_INT128__)
#define FX_HAVE_INT128 1
#else
#define FX_HAVE_INT128 0
#endif

/* Compiler features: forced inlining (the span template relies on it), count leading
 * zeros, a type attribute for word-wide stores into buffers of narrower types, and a
 * barrier after which memory is read again (FX_RELOAD_BARRIER: a loop then re-reads a
 * value rather than keep a copy on the stack; FX_ESCAPE(p): the object at p is kept in memory,
 * so that the barrier makes its reads memory operands), and whether a value is a
 * compile-time constant (FX_KEY_IS_CONSTANT: a specialised span loop's key). */
/* Built for size (-Os): hot helpers are then left to the compiler's inlining, since the
 * code-size bound is measured at -Os (FX_OPT_SIZE). */
#if defined(__OPTIMIZE_SIZE__)
#define FX_OPT_SIZE 1
#else
#define FX_OPT_SIZE 0
#endif

#if defined(__GNUC__)
#define FX_INLINE __attribute__((__always_inline__)) inline
#define FX_NOINLINE __attribute__((__noinline__))
#define FX_FLATTEN __attribute__((__flatten__)) /* every call in the function inlined */
#define FX_HAVE_BUILTIN_CLZ 1
#define FX_HAVE_MAY_ALIAS 1
#define FX_MAY_ALIAS __attribute__((__may_alias__))
#define FX_RELOAD_BARRIER() __asm__ __volatile__("" ::: "memory") /* memory is read again after it */
#define FX_ESCAPE(p) __asm__ __volatile__("" : : "r"(p) : "memory") /* *p lives in memory */
#define FX_KEY_IS_CONSTANT(k) __builtin_constant_p(k) /* a specialised span loop's key */
#else
#define FX_INLINE inline
#define FX_NOINLINE
#define FX_FLATTEN
#define FX_HAVE_BUILTIN_CLZ 0
#define FX_HAVE_MAY_ALIAS 0
#define FX_MAY_ALIAS
#define FX_RELOAD_BARRIER() ((void)0)
#define FX_ESCAPE(p) ((void)(p))
#define FX_KEY_IS_CONSTANT(k) 0
#endif
/* FX_INLINE where built for speed; at -Os the compiler decides (the code-size bounds are
 * measured there). */
#if FX_OPT_SIZE
#define FX_SPEED_INLINE inline
#else
#define FX_SPEED_INLINE FX_INLINE
#endif

/* Inline assembly and vector types (see above). */
#if !defined(FX_NO_ASM) && defined(__GNUC__) && defined(__thumb2__) && defined(__ARM_ARCH_PROFILE) && \
    __ARM_ARCH_PROFILE == 'M'
#define FX_ASM_THUMB2 1
#else
#define FX_ASM_THUMB2 0
#endif
#if !defined(FX_NO_ASM) && defined(__GNUC__) && defined(__thumb__) && FX_ARCH_ARMV6M
#define FX_ASM_THUMB1 1
#else
#define FX_ASM_THUMB1 0
#endif
#if !defined(FX_NO_ASM) && defined(__GNUC__) && (defined(__SSE2__) || defined(__aarch64__))
#define FX_HAVE_VEC16 1
#else
#define FX_HAVE_VEC16 0
#endif
#if !defined(FX_NO_ASM) && defined(__SSE2__)
#define FX_HAVE_SSE2 1
#else
#define FX_HAVE_SSE2 0
#endif
#if !defined(FX_NO_ASM) && defined(__ARM_FEATURE_SIMD32) && defined(__GNUC__)
#define FX_HAVE_SIMD32 1
#else
#define FX_HAVE_SIMD32 0
#endif

/* Byte order: 16-bit texels are read with one load where the target is little-endian. */
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define FX_LITTLE_ENDIAN 1
#else
#define FX_LITTLE_ENDIAN 0
#endif

#endif
