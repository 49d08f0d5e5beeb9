/*
 * semihost.c — Arm semihosting calls for the qemu-mps2 port (see mps2.h). On M-profile
 * cores the call is `bkpt 0xab` with the operation in r0 and its argument block in r1;
 * QEMU performs it on the host when run with -semihosting-config enable=on,target=native.
 */
#include "mps2.h"

int mps2_semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static size_t length(const char *s)
{
    size_t n = 0;
    while (s[n])
        n++;
    return n;
}

void mps2_write0(const char *s)
{
    mps2_semihost(MPS2_SYS_WRITE0, s);
}

int mps2_open(const char *path, int mode)
{
    uintptr_t block[3];
    block[0] = (uintptr_t)path;
    block[1] = (uintptr_t)mode;
    block[2] = length(path);
    return mps2_semihost(MPS2_SYS_OPEN, block);
}

int mps2_write(int handle, const void *data, size_t n)
{
    uintptr_t block[3];
    block[0] = (uintptr_t)handle;
    block[1] = (uintptr_t)data;
    block[2] = n;
    return mps2_semihost(MPS2_SYS_WRITE, block) == 0 ? 0 : -1; /* returns the bytes NOT written */
}

int mps2_close(int handle)
{
    uintptr_t block[1];
    block[0] = (uintptr_t)handle;
    return mps2_semihost(MPS2_SYS_CLOSE, block) == 0 ? 0 : -1;
}

int mps2_cmdline(char *buf, int size)
{
    uintptr_t block[2];
    if (size < 1)
        return -1;
    block[0] = (uintptr_t)buf;
    block[1] = (uintptr_t)size;
    if (mps2_semihost(MPS2_SYS_GET_CMDLINE, block) != 0)
        return -1;
    buf[size - 1] = 0;
    return (int)length(buf);
}

void mps2_exit(int status)
{
    uintptr_t block[2];
    block[0] = MPS2_ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uintptr_t)status;
    mps2_semihost(MPS2_SYS_EXIT_EXTENDED, block);
    /* Not reached under QEMU; a debugger without EXIT_EXTENDED gets the plain exit. */
    mps2_semihost(MPS2_SYS_EXIT, (const void *)(uintptr_t)MPS2_ADP_STOPPED_APPLICATION_EXIT);
    for (;;)
        ;
}
