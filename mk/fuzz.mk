# The fuzz targets (issue 5: the asset loader; issue 8: the rasteriser and vertex stage):
#   $(B)/bin/fixel-asset-check FILE   runs fx_asset_open on a file, prints the verdict and counts
#   $(B)/bin/fixel-asset-seeds DIR    writes the loader's seed corpus (the loader tests' assets)
#   $(B)/fuzz/fuzz_asset              libFuzzer target for fx_asset_open (clang, ASan + UBSan)
#   $(B)/bin/fixel-raster-seeds DIR   writes the raster fuzzer's seed corpus (tests/fuzz/raster_seeds.c)
#   $(B)/fuzz/fuzz_raster             libFuzzer target for fx_raster_*, fx_draw_* and fx_draw_clip_*
#                                     (tests/fuzz/fuzz_raster.c: guard bytes, bands == bin == full frame)
#   $(B)/fuzz/fuzz_raster_halves      the same on the core's ARMv6-M arithmetic (FUZZ_HALVES_FLAGS)
#   make fuzz [FUZZ_TIME=60]          fuzzes the loader, then the rasteriser, FUZZ_TIME seconds
#                                     each; new inputs
#                                     go to $(B)/fuzz/corpus and $(B)/fuzz/raster-corpus, crashes to
#                                     $(B)/fuzz/crash-* and $(B)/fuzz/raster-crash-*
# tests/checks/asset_fuzz.sh and raster_fuzz.sh run each for a fixed, seeded number of inputs
# as part of `make test`, after proving that a planted out-of-bounds access is reported.

FUZZ_CC ?= clang
FUZZ_FLAGS := -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
              -fno-omit-frame-pointer
FUZZ_TIME ?= 60
# find, not wildcard: the core's sources may live in per-stage folders under src/.
CORE_HDRS := $(shell find firmware/core/include firmware/core/src -name '*.h' -o -name '*.inc')
FUZZ_ALL_INC := $(CORE_INC) $(addprefix -I,$(shell find firmware/core/src -type d))

# Their command lines follow sim/common/fx_cli.h ($(FX_CLI_SRC), compiled in with them).
FX_CLI_DEPS := $(FX_CLI_SRC) sim/common/fx_cli.h $(FX_VERSION_FILE)
FX_CLI_BUILD := -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wpedantic -Werror $(FX_CLI_FLAGS) -Isim/common

$(B)/bin/fixel-asset-check: tests/tools/fixel_asset_check.c $(B)/host/libfixel.a $(CORE_HDRS) $(FX_CLI_DEPS)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) $(FX_CLI_BUILD) $(CORE_INC) -o $@ \
	  tests/tools/fixel_asset_check.c $(FX_CLI_SRC) $(B)/host/libfixel.a

$(B)/host/fx_cli_for_cxx.o: $(FX_CLI_DEPS)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) $(FX_CLI_BUILD) -c -o $@ $(FX_CLI_SRC)

$(B)/bin/fixel-asset-seeds: tests/fuzz/asset_seeds.cpp tests/unit/test_asset_builder.h $(B)/host/libfixel.a \
                            $(B)/host/fx_cli_for_cxx.o
	@mkdir -p $(@D)
	$(HOST_CXX) $(HOST_OPT) $(TEST_CXXFLAGS) -Isim/common -o $@ tests/fuzz/asset_seeds.cpp \
	  $(B)/host/fx_cli_for_cxx.o $(B)/host/libfixel.a

# The loader (asset/: fx_asset*.c, fx_crc32.c: all it links against) is compiled
# into the fuzzer by clang with the fuzzer's instrumentation.
FUZZ_CORE_SRCS := $(shell find firmware/core/src/asset -name 'fx_asset*.c' -o -name 'fx_crc32.c')
$(B)/fuzz/fuzz_asset: tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS) $(CORE_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -std=c99 -Wall -Wextra -Werror $(FUZZ_ALL_INC) -o $@ \
	  tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS)

# The same with a planted out-of-bounds read: asset_fuzz.sh proves the fuzzer reports it.
$(B)/fuzz/fuzz_asset_selftest: tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS) $(CORE_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -DFXA_FUZZ_SELFTEST -std=c99 -Wall -Wextra -Werror $(FUZZ_ALL_INC) -o $@ \
	  tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS)

ALL_BUILDS += $(B)/bin/fixel-asset-check $(B)/bin/fixel-asset-seeds
TOOLS += $(B)/bin/fixel-asset-check $(B)/bin/fixel-asset-seeds $(B)/bin/fixel-raster-seeds

# The raster fuzzer links the whole core, compiled by clang with the fuzzer's coverage
# instrumentation and the sanitizers, one object per source (found by find, so per-stage
# folders under firmware/core/src work; every folder is on the include path). The core's
# warning contract is gcc's C99_STRICT (mk/core.mk): here its warnings are shown, not fatal
# (clang 14's -Wunused-but-set-parameter on fx_span_generic.inc's unused alpha is known).
FUZZ_OBJ_FLAGS := -g -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all \
                  -fno-omit-frame-pointer -Wno-unused-but-set-parameter
FUZZ_ALL_SRCS := $(shell find firmware/core/src -name '*.c')
FUZZ_ALL_OBJS := $(FUZZ_ALL_SRCS:firmware/core/src/%.c=$(B)/fuzz/core/%.o)
RASTER_FUZZ_SRCS := tests/fuzz/fuzz_raster.c tests/fuzz/raster_input.h

$(B)/fuzz/core/%.o: firmware/core/src/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_OBJ_FLAGS) -std=c99 -Wall -Wextra $(FUZZ_ALL_INC) -MMD -MP -c $< -o $@
-include $(FUZZ_ALL_OBJS:.o=.d)

# The same core with the ARMv6-M arithmetic (fx_config.h: FX_MUL64_HALVES, the 64-bit
# products composed of 16-bit halves; no divide instruction, so the reciprocals from their
# table and the 64-bit divides from the core's own loops), as the Cortex-M0+ builds compute
# them, so that the sanitizers see those forms too (fuzz_raster_halves).
FUZZ_HALVES_FLAGS := -DFX_MUL64_HALVES=1 -DFX_HAVE_DIV64=0 -DFX_HAVE_DIV32=0
FUZZ_HALVES_OBJS := $(FUZZ_ALL_SRCS:firmware/core/src/%.c=$(B)/fuzz/core-halves/%.o)
$(B)/fuzz/core-halves/%.o: firmware/core/src/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_OBJ_FLAGS) $(FUZZ_HALVES_FLAGS) -std=c99 -Wall -Wextra $(FUZZ_ALL_INC) -MMD -MP -c $< -o $@
-include $(FUZZ_HALVES_OBJS:.o=.d)

# $(call raster_fuzzer,NAME,EXTRA_FLAGS,CORE_OBJS)
define raster_fuzzer
$(B)/fuzz/$(1): $(RASTER_FUZZ_SRCS) $(3)
	@mkdir -p $$(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(2) -std=c99 -Wall -Wextra -Werror $(CORE_INC) -o $$@ \
	  tests/fuzz/fuzz_raster.c $(3)
endef
$(eval $(call raster_fuzzer,fuzz_raster,,$(FUZZ_ALL_OBJS)))
# With a planted write past a colour band: raster_fuzz.sh proves the guard check reports it.
$(eval $(call raster_fuzzer,fuzz_raster_selftest,-DFXR_SELFTEST,$(FUZZ_ALL_OBJS)))
$(eval $(call raster_fuzzer,fuzz_raster_halves,$(FUZZ_HALVES_FLAGS),$(FUZZ_HALVES_OBJS)))

$(B)/bin/fixel-raster-seeds: tests/fuzz/raster_seeds.c tests/fuzz/raster_input.h $(CORE_HDRS) $(FX_CLI_DEPS)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) $(FX_CLI_BUILD) $(CORE_INC) -o $@ tests/fuzz/raster_seeds.c $(FX_CLI_SRC)

ALL_BUILDS += $(B)/bin/fixel-raster-seeds $(B)/fuzz/fuzz_raster $(B)/fuzz/fuzz_raster_selftest \
              $(B)/fuzz/fuzz_raster_halves

RASTER_FUZZER := fuzz_raster

fuzz: $(B)/fuzz/fuzz_asset $(B)/bin/fixel-asset-seeds $(B)/fuzz/$(RASTER_FUZZER) $(B)/bin/fixel-raster-seeds ## fuzz the .fxa loader, then the rasteriser, FUZZ_TIME s each (default 60)
	@mkdir -p $(B)/fuzz/corpus $(B)/fuzz/seeds $(B)/fuzz/raster-corpus $(B)/fuzz/raster-seeds
	$(B)/bin/fixel-asset-seeds $(B)/fuzz/seeds
	$(B)/bin/fixel-raster-seeds $(B)/fuzz/raster-seeds
	@status=0; \
	echo "== fuzz_asset for $(FUZZ_TIME) s"; \
	$(B)/fuzz/fuzz_asset -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(B)/fuzz/ \
	  $(B)/fuzz/corpus $(B)/fuzz/seeds || status=1; \
	echo "== $(RASTER_FUZZER) for $(FUZZ_TIME) s"; \
	$(B)/fuzz/$(RASTER_FUZZER) -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(B)/fuzz/raster- \
	  $(B)/fuzz/raster-corpus $(B)/fuzz/raster-seeds || status=1; \
	exit $$status
