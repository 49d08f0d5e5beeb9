/*
 * bench_port.c — what the anchor benchmark program (firmware/apps/bench/anchor_bench.h)
 * needs from a port, on qemu-mps2: semihosting for the command line, the text output
 * (QEMU's stderr) and the frame files (host files relative to QEMU's working directory),
 * and the stack painting of stack.c.
 */
#include "anchor_bench.h"
#include "mps2.h"

int anchor_bench_port_cmdline(char *buf, int size)
{
    return mps2_cmdline(buf, size);
}

void anchor_bench_port_print(const char *s)
{
    mps2_write0(s);
}

int anchor_bench_port_open(const char *path)
{
    return mps2_open(path, MPS2_OPEN_WB);
}

int anchor_bench_port_write(int handle, const void *p, size_t n)
{
    return mps2_write(handle, p, n);
}

void anchor_bench_port_close(int handle)
{
    mps2_close(handle);
}

void anchor_bench_port_stack_paint(void)
{
    mps2_stack_paint();
}

uintptr_t anchor_bench_port_stack_lowest(void)
{
    return mps2_stack_lowest();
}

/* A leaf that pushes nothing: its stack pointer is its caller's. */
__attribute__((noinline)) uintptr_t anchor_bench_port_sp(void)
{
    return mps2_sp();
}
