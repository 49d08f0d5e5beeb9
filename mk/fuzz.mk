# The asset loader's tools and fuzzing (issue 5; docs/asset-format.md):
#   $(B)/bin/fixel-asset-check FILE   runs fx_asset_open on a file, prints the verdict and counts
#   $(B)/bin/fixel-asset-seeds DIR    writes the fuzz seed corpus (the loader tests' assets)
#   $(B)/fuzz/fuzz_asset              libFuzzer target for fx_asset_open (clang, ASan + UBSan)
#   make fuzz [FUZZ_TIME=60]          fuzzes the loader for FUZZ_TIME seconds; new inputs
#                                     go to $(B)/fuzz/corpus, crashes to $(B)/fuzz/crash-*
# tests/checks/asset_fuzz.sh runs the fuzzer for a fixed 20000 inputs as part of `make test`.

FUZZ_CC ?= clang
FUZZ_FLAGS := -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
              -fno-omit-frame-pointer
FUZZ_TIME ?= 60
CORE_HDRS := $(wildcard firmware/core/include/fixel/*.h) $(shell find firmware/core/src -name '*.h' -o -name '*.inc')

$(B)/bin/fixel-asset-check: tests/tools/fixel_asset_check.c $(B)/host/libfixel.a $(CORE_HDRS)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_OPT) -std=c99 -Wall -Wextra -Wpedantic -Werror $(CORE_INC) -o $@ \
	  tests/tools/fixel_asset_check.c $(B)/host/libfixel.a

$(B)/bin/fixel-asset-seeds: tests/fuzz/asset_seeds.cpp tests/unit/test_asset_builder.h $(B)/host/libfixel.a
	@mkdir -p $(@D)
	$(HOST_CXX) $(HOST_OPT) $(TEST_CXXFLAGS) -o $@ tests/fuzz/asset_seeds.cpp $(B)/host/libfixel.a

# The loader's part of the core (fx_asset*.c, fx_crc32.c: all it links against) is compiled
# into the fuzzer by clang with the fuzzer's instrumentation.
FUZZ_CORE_SRCS := $(wildcard firmware/core/src/asset/*.c)
$(B)/fuzz/fuzz_asset: tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS) $(CORE_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -std=c99 -Wall -Wextra -Werror $(CORE_INC) -Ifirmware/core/src -o $@ \
	  tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS)

# The same with a planted out-of-bounds read: asset_fuzz.sh proves the fuzzer reports it.
$(B)/fuzz/fuzz_asset_selftest: tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS) $(CORE_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -DFXA_FUZZ_SELFTEST -std=c99 -Wall -Wextra -Werror $(CORE_INC) -Ifirmware/core/src -o $@ \
	  tests/fuzz/fuzz_asset.c $(FUZZ_CORE_SRCS)

ALL_BUILDS += $(B)/bin/fixel-asset-check $(B)/bin/fixel-asset-seeds

fuzz: $(B)/fuzz/fuzz_asset $(B)/bin/fixel-asset-seeds ## fuzz the .fxa loader for FUZZ_TIME seconds (default 60)
	@mkdir -p $(B)/fuzz/corpus $(B)/fuzz/seeds
	$(B)/bin/fixel-asset-seeds $(B)/fuzz/seeds
	$(B)/fuzz/fuzz_asset -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(B)/fuzz/ \
	  $(B)/fuzz/corpus $(B)/fuzz/seeds
