/*
 * stack.c — stack high-water measurement for the qemu-mps2 port (see mps2.h).
 *
 * mps2_stack_paint() fills the stack from __stack_limit up to a little below its own
 * frame with MPS2_STACK_PATTERN; after the code under test ran, mps2_stack_lowest() scans
 * up from __stack_limit for the first word that no longer holds the pattern. The caller
 * takes the difference to the stack pointer it had when it called the code under test.
 * The writes go through a volatile pointer so that the compiler cannot turn the loop into
 * a memset call (whose own frame would lie in the painted area).
 */
#include "mps2.h"

#define MARGIN_WORDS 16 /* left unpainted below this function's frame */

void mps2_stack_paint(void)
{
    volatile uint32_t *p = __stack_limit;
    uintptr_t end = mps2_sp() - MARGIN_WORDS * 4u;
    while ((uintptr_t)p < end)
        *p++ = MPS2_STACK_PATTERN;
}

uintptr_t mps2_stack_lowest(void)
{
    const volatile uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == MPS2_STACK_PATTERN)
        p++;
    return (uintptr_t)p;
}
