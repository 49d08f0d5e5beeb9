# Apps (firmware/apps: the anchor scene, the demo) and their host runners (sim/headless):
#   make run    the demo in fixel-sim's window; without a display headless: $(B)/out/demo.png, demo.gif
#   make bench  instruction counts of the anchor scene: $(B)/bench/results.json
#
# The app code is portable C99 like the core, so it is compiled with the core's strict
# flags for the host (-O2, and the sanitizer profile for the tests) and, as a check that
# it stays integer-only and portable, for Cortex-M0+ too.

APPS_INC := -Ifirmware/apps/scenes -Ifirmware/apps/demo -Ifirmware/apps/viewer -Ifirmware/drivers/include -Isim/common
APP_SRCS := $(wildcard firmware/apps/scenes/*.c) $(wildcard firmware/apps/demo/*.c) $(wildcard firmware/apps/viewer/*.c)

# The demo's model (firmware/apps/demo/demo_model.h): models/demo.fxa as a C array, made with
# od and sed (coreutils: no Python, no xxd), 4-byte aligned through a union. MODEL=FILE.fxa
# builds the demo — the model viewer turning a model built into the image — with another
# model, in every image and in fixel-sim's demo alike (docs/ports.md); the stamp holds the
# file's path, so a change of MODEL regenerates the array.
DEMO_MODEL_FXA := $(if $(MODEL),$(MODEL),models/demo.fxa)
ifeq ($(filter %.fxa,$(DEMO_MODEL_FXA)),)
$(error MODEL must be an .fxa file (fixel convert MODEL.gltf -o MODEL.fxa), got '$(MODEL)')
endif
DEMO_MODEL_STAMP := $(B)/gen/demo_model.src
$(shell mkdir -p $(B)/gen && { echo '$(abspath $(DEMO_MODEL_FXA))' | cmp -s - $(DEMO_MODEL_STAMP) || \
  echo '$(abspath $(DEMO_MODEL_FXA))' > $(DEMO_MODEL_STAMP); })
$(B)/gen/demo_model_fxa.c: $(DEMO_MODEL_FXA) $(DEMO_MODEL_STAMP) mk/apps.mk
	@mkdir -p $(@D)
	@n=$$(wc -c < $<); { \
	  echo '/* Generated from $< by mk/apps.mk: do not edit. */'; \
	  echo '#include <stdint.h>'; \
	  echo "static const union { uint32_t align; uint8_t bytes[$$n]; } data = { .bytes = {"; \
	  od -An -v -tx1 $< | sed -e 's/ *\([0-9a-f][0-9a-f]\)/0x\1,/g'; \
	  echo '} };'; \
	  echo 'const uint8_t *const demo_model_fxa = data.bytes;'; \
	  echo "const uint32_t demo_model_fxa_size = $$n;"; \
	} > $@.tmp && mv $@.tmp $@

# $(call apps_profile,PROFILE,CC,FLAGS,AR): $(B)/PROFILE/libfxapps.a
define apps_profile
APP_OBJS_$(1) := $$(APP_SRCS:firmware/apps/%.c=$(B)/$(1)/apps/%.o) $(B)/$(1)/apps/gen/demo_model_fxa.o
$(B)/$(1)/apps/%.o: firmware/apps/%.c
	@mkdir -p $$(@D)
	$(2) $(3) $(C99_STRICT) $(CORE_INC) $(APPS_INC) -MMD -MP -c $$< -o $$@
$(B)/$(1)/apps/gen/demo_model_fxa.o: $(B)/gen/demo_model_fxa.c
	@mkdir -p $$(@D)
	$(2) $(3) $(C99_STRICT) -c $$< -o $$@
$(B)/$(1)/libfxapps.a: $$(APP_OBJS_$(1))
	@rm -f $$@
	$(4) rcs $$@ $$^
-include $$(APP_OBJS_$(1):.o=.d)
endef

$(eval $(call apps_profile,host,$(HOST_CC),$(HOST_OPT),ar))
$(eval $(call apps_profile,san,$(HOST_CC),$(SAN_OPT),ar))
$(eval $(call apps_profile,m0plus,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OPT),$(ARM_PREFIX)ar))

# Host runners: C99 with POSIX, warnings as errors, linked with the host profile.
RUNNER_CFLAGS := $(HOST_OPT) -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror \
                 $(CORE_INC) $(APPS_INC) -I/usr/include/stb $(FX_CLI_FLAGS)
FX_PNG_SRC := $(wildcard sim/common/fx_png.c)
# Every runner's command line: sim/common/fx_cli.c (the conventions, the version).
RUNNER_CLI_OBJ := $(FX_CLI_SRC:sim/%.c=$(B)/host/runners/%.o)
$(RUNNER_CLI_OBJ): $(FX_VERSION_FILE)

$(B)/host/runners/%.o: sim/%.c
	@mkdir -p $(@D)
	$(HOST_CC) $(RUNNER_CFLAGS) -MMD -MP -c $< -o $@
-include $(wildcard $(B)/host/runners/*/*.d)

# -z now: symbols bound at load, so the first libc call inside the frame does not run the
# dynamic linker's lazy resolver on the measured stack (--stack: 2.4 KB of saved registers).
$(B)/bin/fixel-bench: $(B)/host/runners/headless/fixel_bench.o $(B)/host/runners/headless/tri_count.o \
                      $(RUNNER_CLI_OBJ) $(B)/host/libfxapps.a $(B)/host/libfixel.a
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) -o $@ $^ -pthread -Wl,-z,now

$(B)/bin/fixel-demo: $(B)/host/runners/headless/fixel_demo.o $(B)/host/runners/headless/tri_count.o \
                     $(FX_PNG_SRC:sim/%.c=$(B)/host/runners/%.o) $(RUNNER_CLI_OBJ) \
                     $(B)/host/libfxapps.a $(B)/host/libfixel.a
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) -o $@ $^ -lstb -lm

# Code size for the bench report: the core at -Os (host, Cortex-M0+, Cortex-M4F), and a
# Cortex-M link of just what the anchor scene uses (link map: $(B)/<profile>/anchor_link.map).
$(eval $(call core_profile,host-Os,$(HOST_CC),-Os,ar))
ARM_OS := -Os -ffunction-sections -fdata-sections
# At -Os GCC allocates registers with the whole function as one region (-fira-region=one),
# which leaves the textured pixel loop's values on the stack around its chunk walk; with the
# loops as regions the textured loops keep them in registers (measured, docs/bench.md: M4F
# -Os textured 7 % fewer instructions, M0+ 0.6 %, 76 B smaller). The untextured loops get
# worse that way (M4F +5 %), so only this object; -O2 allocates per loop already.
ARM_OS_OBJ_span/fx_span_tex := -fira-region=all
$(eval $(call core_profile,m0plus-Os,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OS),$(ARM_PREFIX)ar,ARM_OS))
$(eval $(call core_profile,m4f-Os,$(ARM_PREFIX)gcc,$(M4F_FLAGS) $(ARM_OS),$(ARM_PREFIX)ar,ARM_OS))
$(eval $(call apps_profile,m0plus-Os,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OS),$(ARM_PREFIX)ar))
$(eval $(call apps_profile,m4f-Os,$(ARM_PREFIX)gcc,$(M4F_FLAGS) $(ARM_OS),$(ARM_PREFIX)ar))
$(B)/m0plus-Os/anchor_link.elf: ARM_LINK_FLAGS := $(M0PLUS_FLAGS)
$(B)/m4f-Os/anchor_link.elf: ARM_LINK_FLAGS := $(M4F_FLAGS)
$(B)/%-Os/anchor_link.elf: firmware/apps/scenes/link_probe/anchor_link_main.c $(B)/%-Os/libfxapps.a $(B)/%-Os/libfixel.a
	$(ARM_PREFIX)gcc $(ARM_LINK_FLAGS) $(ARM_OS) $(C99_STRICT) $(CORE_INC) $(APPS_INC) --specs=nosys.specs \
	  -Wl,--gc-sections -Wl,-Map=$(@:.elf=.map) -o $@ $^
# The minimal configuration the page asks about: only the specialised RGB565 LE Gouraud +
# depth LEQUAL loop and the vertex stage (every other FX_CONFIG_* switch of fx_config.h at 0;
# tests/python/test_core_structure.py checks that it names every switch and compiles).
FX_MINIMAL_CONFIG := -DFX_CONFIG_SPECIALISED=1 -DFX_CONFIG_RGB565_BE=0 -DFX_CONFIG_GENERIC=0 \
  -DFX_CONFIG_PERSPECTIVE=0 -DFX_CONFIG_TEXTURE=0 -DFX_CONFIG_BIN=0 -DFX_CONFIG_LINES=0 $(FX_NO_FAST_FORMS)
$(eval $(call core_profile,m0plus-min,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OS) $(FX_MINIMAL_CONFIG),$(ARM_PREFIX)ar,ARM_OS))
$(eval $(call apps_profile,m0plus-min,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OS) $(FX_MINIMAL_CONFIG),$(ARM_PREFIX)ar))
$(B)/m0plus-min/anchor_link.elf: firmware/apps/scenes/link_probe/anchor_link_main.c $(B)/m0plus-min/libfxapps.a $(B)/m0plus-min/libfixel.a
	$(ARM_PREFIX)gcc $(M0PLUS_FLAGS) $(ARM_OS) $(FX_MINIMAL_CONFIG) $(C99_STRICT) $(CORE_INC) $(APPS_INC) \
	  --specs=nosys.specs -Wl,--gc-sections -Wl,-Map=$(@:.elf=.map) -o $@ $^
# The cost of each switch: the core for Cortex-M0+ at -Os with that one FX_CONFIG_* switch of
# fx_config.h at 0, $(B)/size/no-<SWITCH>/libfixel.a (scripts/code_size.py compares them).
FX_SWITCHES := $(shell sed -n 's/^\#ifndef FX_CONFIG_\([A-Z0-9_]*\).*/\1/p' firmware/core/include/fixel/fx_config.h)
$(foreach s,$(FX_SWITCHES),$(eval $(call core_profile,size/no-$(s),$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OS) -DFX_CONFIG_$(s)=0,$(ARM_PREFIX)ar,ARM_OS)))
BENCH_SIZE_BUILDS := $(B)/m0plus/libfixel.a $(B)/m4f/libfixel.a $(B)/host-Os/libfixel.a \
                     $(B)/m0plus-Os/libfixel.a $(B)/m4f-Os/libfixel.a \
                     $(B)/m0plus-Os/anchor_link.elf $(B)/m4f-Os/anchor_link.elf

# Tests of the scene link the apps library of their own profile.
$(B)/host/tests/test_scene_anchor: $(B)/host/libfxapps.a
$(B)/host/tests/test_scene_anchor: LDLIBS_test_scene_anchor := $(B)/host/libfxapps.a $(B)/host/libfixel.a
$(B)/san/tests/test_scene_anchor: $(B)/san/libfxapps.a
$(B)/san/tests/test_scene_anchor: LDLIBS_test_scene_anchor := $(B)/san/libfxapps.a $(B)/san/libfixel.a

APPS_BUILDS := $(B)/host/libfxapps.a $(B)/m0plus/libfxapps.a $(B)/bin/fixel-bench $(B)/bin/fixel-demo
ALL_BUILDS += $(APPS_BUILDS)
TOOLS += $(B)/bin/fixel-bench $(B)/bin/fixel-demo

.PHONY: run bench bench-size apps
apps: $(APPS_BUILDS)

# Only fixel-sim and what it links (bootstrap.sh run: the compiler, SDL2, the venv). A window
# when there is a display (and it opens), otherwise the headless run and its files.
run: ## the demo in fixel-sim's window; without a display headless: $(B)/out/demo.png, demo.gif and the figures
	@bash scripts/bootstrap.sh run
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/bin/fixel-sim
	@if [ -n "$${DISPLAY:-}$${WAYLAND_DISPLAY:-}" ] && $(B)/bin/fixel-sim --window; then :; else \
	  echo "make run: no window: a headless run of the demo (fixel-sim --headless)"; \
	  $(B)/bin/fixel-sim --headless --out $(B)/out/demo.png --gif $(B)/out/demo.gif && \
	  echo "make run: wrote $(B)/out/demo.png (the last frame) and $(B)/out/demo.gif (every frame)"; fi

# The builds of the code-size part that may fail (a switch that breaks the build is reported,
# not fatal): each switch at 0, then the minimal configuration's link. A failed build leaves
# no archive or map behind, so no stale figure is read (the minimal link is redone each time).
define bench_size_optional
	@mkdir -p $(B)/size && rm -f $(B)/m0plus-min/anchor_link.map $(B)/m0plus-min/anchor_link.elf
	@for s in $(FX_SWITCHES); do rm -f $(B)/size/no-$$s/libfixel.a; \
	  $(MAKE) --no-print-directory -j$(JOBS) $(B)/size/no-$$s/libfixel.a >$(B)/size/no-$$s.log 2>&1 || \
	  echo "bench: the core does not build with FX_CONFIG_$$s=0 (see $(B)/size/no-$$s.log); its cost is left out"; \
	done
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/m0plus-min/anchor_link.elf >$(B)/bench-minimal.log 2>&1 || \
	  echo "bench: the minimal configuration does not build (see $(B)/bench-minimal.log); its size is left out"
endef

bench: ## instructions per frame of the anchor scene: x86-64 (callgrind), Cortex-M0+/M4F (QEMU): $(B)/bench/results.json
	@bash scripts/bootstrap.sh
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/bin/fixel-bench $(BENCH_SIZE_BUILDS) $(BENCH_QEMU_BUILDS)
	$(bench_size_optional)
	@$(PY) scripts/bench_report.py --build $(B)

bench-size: ## only the code-size part of make bench: per stage folder, per FX_CONFIG_* switch, minimal link
	@bash scripts/bootstrap.sh
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/m0plus-Os/libfixel.a $(B)/m0plus-Os/anchor_link.elf
	$(bench_size_optional)
	@$(PY) scripts/code_size.py --build $(B) --json $(B)/bench/code_size.json
