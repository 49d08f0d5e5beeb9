# The renderer core (firmware/core) built once per profile into $(B)/<profile>/libfixel.a.
# A profile is: name, C compiler, flags, archiver.

# One folder per pipeline stage (math/, vertex/, raster/, span/, texture/, format/, frame/,
# palette/, asset/); internal headers are included as "stage/file.h" from firmware/core/src.
CORE_SRCS := $(sort $(shell find firmware/core/src -name '*.c'))
CORE_SRC_INC := -Ifirmware/core/src

# $(call core_profile,NAME,CC,FLAGS,AR[,SET]): SET names per-object flags, $(SET)_OBJ_<stem>
# for firmware/core/src/<stem>.c (mk/apps.mk: ARM_OS_OBJ_span/fx_span_tex)
define core_profile
CORE_OBJS_$(1) := $$(CORE_SRCS:firmware/core/src/%.c=$(B)/$(1)/core/%.o)
$(B)/$(1)/core/%.o: firmware/core/src/%.c
	@mkdir -p $$(@D)
	$(2) $(3) $$(if $(5),$$($(5)_OBJ_$$*)) $(C99_STRICT) $(CORE_INC) $(CORE_SRC_INC) -MMD -MP -c $$< -o $$@
$(B)/$(1)/libfixel.a: $$(CORE_OBJS_$(1))
	@rm -f $$@
	$(4) rcs $$@ $$^
-include $$(CORE_OBJS_$(1):.o=.d)
endef

$(eval $(call core_profile,host,$(HOST_CC),$(HOST_OPT),ar))
$(eval $(call core_profile,san,$(HOST_CC),$(SAN_OPT),ar))
$(eval $(call core_profile,m0plus,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OPT),$(ARM_PREFIX)ar))
$(eval $(call core_profile,m3,$(ARM_PREFIX)gcc,$(M3_FLAGS) $(ARM_OPT),$(ARM_PREFIX)ar))
$(eval $(call core_profile,m4f,$(ARM_PREFIX)gcc,$(M4F_FLAGS) $(ARM_OPT),$(ARM_PREFIX)ar))
# The fast forms the core keeps beside its general ones (the same bits, more code, fx_config.h)
# left out: the minimal configuration does (mk/apps.mk); the host core without them runs the
# bench's frames ($(B)/host-nofast/fixel-bench) and the conformance suites (tests/tests.mk) again.
FX_NO_FAST_FORMS := -DFX_CONFIG_FAST_PATHS=0 -DFX_CONFIG_FAST_TRANSFORM=0
$(eval $(call core_profile,host-nofast,$(HOST_CC),$(HOST_OPT) $(FX_NO_FAST_FORMS),ar))

CORE_LIBS := $(foreach p,host san m0plus m3 m4f,$(B)/$(p)/libfixel.a)
ALL_BUILDS += $(CORE_LIBS)

# The loader's field offsets and sizes, generated from the .fxa layout table (committed;
# tests/python/test_fxa_layout.py checks that it is current). Plain python3: the table
# module uses only the standard library.
ASSET_LAYOUT_H := firmware/core/src/asset/fx_asset_layout.h
$(ASSET_LAYOUT_H): host_tools/fixel/fxa_layout.py
	PYTHONPATH=host_tools python3 -m fixel.fxa_layout > $@.tmp && mv $@.tmp $@
$(filter %/asset/fx_asset.o %/asset/fx_asset_check.o %/asset/fx_asset_view.o,\
  $(foreach p,host san m0plus m3 m4f,$(CORE_OBJS_$(p)))): $(ASSET_LAYOUT_H)

.PHONY: asset-layout
asset-layout: $(ASSET_LAYOUT_H) ## regenerate fx_asset_layout.h from host_tools/fixel/fxa_layout.py
