# Panel drivers and the bus HAL (firmware/drivers, docs/drivers.md): portable C99 like the
# core, built with its strict flags for the host, the sanitizer profile and, as the check
# that they stay integer-only and warning-free on a board, Cortex-M0+:
#   $(B)/<profile>/libfxdrivers.a   (host, san, m0plus)

DRIVERS_INC := -Ifirmware/drivers/include
DRIVER_SRCS := $(sort $(wildcard firmware/drivers/bus/*.c firmware/drivers/panel/*.c))

# $(call drivers_profile,PROFILE,CC,FLAGS,AR)
define drivers_profile
DRIVER_OBJS_$(1) := $$(DRIVER_SRCS:firmware/drivers/%.c=$(B)/$(1)/drivers/%.o)
$(B)/$(1)/drivers/%.o: firmware/drivers/%.c
	@mkdir -p $$(@D)
	$(2) $(3) $(C99_STRICT) $(CORE_INC) $(DRIVERS_INC) -MMD -MP -c $$< -o $$@
$(B)/$(1)/libfxdrivers.a: $$(DRIVER_OBJS_$(1))
	@rm -f $$@
	$(4) rcs $$@ $$^
-include $$(DRIVER_OBJS_$(1):.o=.d)
endef

$(eval $(call drivers_profile,host,$(HOST_CC),$(HOST_OPT),ar))
$(eval $(call drivers_profile,san,$(HOST_CC),$(SAN_OPT),ar))
$(eval $(call drivers_profile,m0plus,$(ARM_PREFIX)gcc,$(M0PLUS_FLAGS) $(ARM_OPT),$(ARM_PREFIX)ar))

ALL_BUILDS += $(foreach p,host san m0plus,$(B)/$(p)/libfxdrivers.a)
