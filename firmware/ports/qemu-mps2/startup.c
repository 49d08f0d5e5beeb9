/*
 * startup.c — vector table and reset handler of the qemu-mps2 port (see mps2.h, mps2.ld).
 *
 * Reset: enable the FPU (CPACR: CP10 and CP11 full access) when the image is built for one
 * (__ARM_FP, e.g. -mfloat-abi=hard on mps2-an386), copy .data from its load address,
 * zero .bss, call main(), exit QEMU with main's return value (semihosting).
 * Every other exception goes to a handler that says which one and exits with
 * MPS2_EXIT_FAULT; each is a weak alias, so a later part of the port (UART, SysTick)
 * overrides it by defining a function of the same name.
 */
#include "mps2.h"

extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
int main(void);

void mps2_reset(void) __attribute__((noreturn));
void mps2_default_handler(void);
void NMI_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void HardFault_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void MemManage_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void BusFault_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void SVC_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void PendSV_Handler(void) __attribute__((weak, alias("mps2_default_handler")));
void SysTick_Handler(void) __attribute__((weak, alias("mps2_default_handler")));

#define MPS2_IRQS 32 /* external interrupts of the AN385/AN386 images (UARTs, timers, ...) */

typedef void (*mps2_handler)(void);
typedef struct mps2_vectors {
    uint32_t *initial_sp;
    mps2_handler system[15]; /* reset .. SysTick */
    mps2_handler irq[MPS2_IRQS];
} mps2_vectors;

__attribute__((section(".vectors"), used)) const mps2_vectors mps2_vector_table = {
    __stack_top,
    {
        mps2_reset, NMI_Handler, HardFault_Handler, MemManage_Handler, BusFault_Handler,
        UsageFault_Handler, 0, 0, 0, 0, SVC_Handler, DebugMon_Handler, 0, PendSV_Handler,
        SysTick_Handler,
    },
    {
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
        mps2_default_handler, mps2_default_handler, mps2_default_handler, mps2_default_handler,
    },
};

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)

void mps2_reset(void)
{
    volatile uint32_t *dst;
    const uint32_t *src;
#if defined(__ARM_FP)
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    /* Volatile stores: the compiler must not turn these loops into memcpy/memset calls,
     * which would run before .data and .bss are set up. */
    for (dst = __data_start, src = __data_load; dst < __data_end;)
        *dst++ = *src++;
    for (dst = __bss_start; dst < __bss_end;)
        *dst++ = 0;
    mps2_exit(main());
}

void mps2_default_handler(void)
{
    static const char hex[] = "0123456789abcdef";
    char msg[] = "qemu-mps2: unexpected exception 0x..\n";
    unsigned n = (unsigned)(SCB_ICSR & 0x1FFu); /* VECTACTIVE: 3 HardFault, 11 SVC, ... */
    msg[34] = hex[(n >> 4) & 15];
    msg[35] = hex[n & 15];
    mps2_write0(msg);
    mps2_exit(MPS2_EXIT_FAULT);
}
