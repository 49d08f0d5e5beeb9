# Cortex-M figures of `make bench`: the anchor scene counted under QEMU.
#
#   $(B)/bench/qemu/libfxcount.so      the TCG plugin that counts (tests/bench/qemu/fxcount.c)
#   $(B)/<profile>/anchor-bench.elf    the bare-metal benchmark program (firmware/apps/bench)
#                                      on the qemu-mps2 port's startup (firmware/ports/qemu-mps2),
#                                      for profile m0plus, m4f (-O2: the headline) and
#                                      m0plus-Os, m4f-Os, m0plus-min (the minimal
#                                      configuration); the link map beside it (.map)
#   $(B)/bin/fixel-bench-Os            the host runner on the -Os core (the x86-64 -Os figure)
#   $(B)/host-nofast/fixel-bench       the host runner on a core without its fast forms
#                                      (FX_NO_FAST_FORMS): the same frames (test_bench_golden;
#                                      a test fixture, not a program of the project: not in bin/)
#
# ARMv6-M images run on mps2-an385, Cortex-M4F ones on mps2-an386 (scripts/bench_qemu.py).

QEMU_PORT_DIR := firmware/ports/qemu-mps2
QEMU_PORT_BASE := $(addprefix $(QEMU_PORT_DIR)/,startup.c semihost.c stack.c)
QEMU_PORT_SRCS := $(QEMU_PORT_BASE) $(QEMU_PORT_DIR)/bench_port.c
BENCH_APP_SRCS := $(wildcard firmware/apps/bench/*.c)
BENCH_ELF_INC := $(CORE_INC) $(APPS_INC) -Ifirmware/apps/bench -I$(QEMU_PORT_DIR)

# The -O2 Cortex-M4F apps library (m0plus, m0plus-Os and m4f-Os are in mk/apps.mk), and
# the host -Os one.
$(eval $(call apps_profile,m4f,$(ARM_PREFIX)gcc,$(M4F_FLAGS) $(ARM_OPT),$(ARM_PREFIX)ar))
$(eval $(call apps_profile,host-Os,$(HOST_CC),-Os,ar))
# The host runner on the core without its fast forms (FX_NO_FAST_FORMS, mk/core.mk): the
# same frames, by the general forms alone.
$(eval $(call apps_profile,host-nofast,$(HOST_CC),$(HOST_OPT) $(FX_NO_FAST_FORMS),ar))

# $(call bench_elf,PROFILE,FLAGS): $(B)/PROFILE/anchor-bench.elf, linked with newlib's libc
# (memset/memcpy) and libgcc (the arithmetic helpers), --gc-sections.
define bench_elf
BENCH_ELF_OBJS_$(1) := $$(patsubst firmware/%.c,$(B)/$(1)/bench/%.o,$(QEMU_PORT_SRCS) $(BENCH_APP_SRCS))
$(B)/$(1)/bench/%.o: firmware/%.c
	@mkdir -p $$(@D)
	$(ARM_PREFIX)gcc $(2) $(C99_STRICT) $(BENCH_ELF_INC) -MMD -MP -c $$< -o $$@
$(B)/$(1)/anchor-bench.elf: $$(BENCH_ELF_OBJS_$(1)) $(B)/$(1)/libfxapps.a $(B)/$(1)/libfixel.a $(QEMU_PORT_DIR)/mps2.ld
	$(ARM_PREFIX)gcc $(2) -nostartfiles -T $(QEMU_PORT_DIR)/mps2.ld -Wl,--gc-sections \
	  -Wl,-Map=$$(@:.elf=.map) -o $$@ $$(BENCH_ELF_OBJS_$(1)) $(B)/$(1)/libfxapps.a $(B)/$(1)/libfixel.a -lc -lgcc
-include $$(BENCH_ELF_OBJS_$(1):.o=.d)
endef

$(eval $(call bench_elf,m0plus,$(M0PLUS_FLAGS) $(ARM_OPT)))
$(eval $(call bench_elf,m0plus-Os,$(M0PLUS_FLAGS) $(ARM_OS)))
$(eval $(call bench_elf,m4f,$(M4F_FLAGS) $(ARM_OPT)))
$(eval $(call bench_elf,m4f-Os,$(M4F_FLAGS) $(ARM_OS)))
# The minimal configuration (mk/apps.mk): run as well as linked, so that its frames are
# checked against the host's and its cost is counted (Gouraud only: it has no texture).
$(eval $(call bench_elf,m0plus-min,$(M0PLUS_FLAGS) $(ARM_OS) $(FX_MINIMAL_CONFIG)))

PLUGIN_CFLAGS := -O2 -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wpedantic -Werror \
                 -fPIC -shared -fvisibility=hidden
$(B)/bench/qemu/libfxcount.so: tests/bench/qemu/fxcount.c tests/bench/qemu/fx_qemu_plugin.h
	@mkdir -p $(@D)
	$(HOST_CC) $(PLUGIN_CFLAGS) -o $@ $<

$(B)/bin/fixel-bench-Os: $(B)/host/runners/headless/fixel_bench.o $(B)/host/runners/headless/tri_count.o \
                         $(RUNNER_CLI_OBJ) $(B)/host-Os/libfxapps.a $(B)/host-Os/libfixel.a
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) -o $@ $^ -pthread -Wl,-z,now

$(B)/host-nofast/fixel-bench: $(B)/host/runners/headless/fixel_bench.o $(B)/host/runners/headless/tri_count.o \
                             $(RUNNER_CLI_OBJ) $(B)/host-nofast/libfxapps.a $(B)/host-nofast/libfixel.a
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) -o $@ $^ -pthread -Wl,-z,now

BENCH_QEMU_BUILDS := $(B)/bench/qemu/libfxcount.so $(B)/bin/fixel-bench-Os $(B)/host-nofast/fixel-bench \
                     $(foreach p,m0plus m0plus-Os m4f m4f-Os m0plus-min,$(B)/$(p)/anchor-bench.elf)
ALL_BUILDS += $(BENCH_QEMU_BUILDS)
TOOLS += $(B)/bin/fixel-bench-Os
