# Host programs of sim/ (non-recursive fragment, included by the top Makefile).
#   $(B)/bin/fixel-rast       the conformance CLI of issue 3 (docs/fixel-rast.md), -O2
#   $(B)/san/bin/fixel-rast   the same under ASan + UBSan, for the extreme-input tests
# sim/common/fx_png.c is the small PNG reader/writer (stb, link -lstb) they share, and
# sim/common/fx_cli.c the command-line conventions of every host program (FX_CLI_SRC, Makefile).

SIM_CFLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wpedantic -Werror \
              $(CORE_INC) -I/usr/include/stb $(FX_CLI_FLAGS)
FIXEL_RAST_SRCS := $(wildcard sim/fixel-rast/*.c) sim/common/fx_png.c $(FX_CLI_SRC)

# $(call sim_profile,PROFILE,OPTFLAGS,BINARY)
define sim_profile
$(B)/$(1)/sim/%.o: sim/%.c
	@mkdir -p $$(@D)
	$(HOST_CC) $(2) $(SIM_CFLAGS) -MMD -MP -c $$< -o $$@
$(3): $$(FIXEL_RAST_SRCS:sim/%.c=$(B)/$(1)/sim/%.o) $(B)/$(1)/libfixel.a
	@mkdir -p $$(@D)
	$(HOST_CC) $(2) -o $$@ $$^ -lstb -lm
-include $$(FIXEL_RAST_SRCS:sim/%.c=$(B)/$(1)/sim/%.d)
$(B)/$(1)/sim/common/fx_cli.o: $(FX_VERSION_FILE)
endef

$(eval $(call sim_profile,host,$(HOST_OPT),$(B)/bin/fixel-rast))
$(eval $(call sim_profile,san,$(SAN_OPT),$(B)/san/bin/fixel-rast))

ALL_BUILDS += $(B)/bin/fixel-rast $(B)/san/bin/fixel-rast
TOOLS += $(B)/bin/fixel-rast
