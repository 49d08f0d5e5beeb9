# Native tests: every tests/unit/test_*.cpp is a GoogleTest binary, built twice —
# $(B)/host/tests/NAME (optimised) and $(B)/san/tests/NAME (ASan + UBSan); the suites of
# NOFAST_UNIT_NAMES a third time, $(B)/host-nofast/tests/NAME (the core without its fast forms).
# tests/reference/*.cpp is the float oracle (GLM, double precision), linked into each.
# A test that needs more libraries sets LDLIBS_<name> (e.g. LDLIBS_test_mesa := -lOSMesa), or
# LDLIBS_<profile>_<name> for libraries of the profile (and lists them as prerequisites);
# one that cannot run under the sanitizers is listed in SAN_SKIP with the reason beside it.

TEST_CXXFLAGS := -std=c++17 -Wall -Wextra -Werror $(CORE_INC) -Ifirmware/core/src -Itests -I/usr/include/stb \
                 -Ifirmware/drivers/include -Isim/panel
UNIT_SRCS := $(wildcard tests/unit/test_*.cpp)
UNIT_NAMES := $(UNIT_SRCS:tests/unit/%.cpp=%)
REF_SRCS := $(wildcard tests/reference/*.cpp)
SAN_SKIP ?=

# $(call test_profile,PROFILE,OPTFLAGS)
define test_profile
REF_OBJS_$(1) := $$(REF_SRCS:tests/reference/%.cpp=$(B)/$(1)/ref/%.o)
$(B)/$(1)/ref/%.o: tests/reference/%.cpp
	@mkdir -p $$(@D)
	$(HOST_CXX) $(2) $(TEST_CXXFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/libfxref.a: $$(REF_OBJS_$(1))
	@rm -f $$@
	ar rcs $$@ $$^
$(B)/$(1)/tests/%.o: tests/unit/%.cpp
	@mkdir -p $$(@D)
	$(HOST_CXX) $(2) $(TEST_CXXFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/tests/%: $(B)/$(1)/tests/%.o $(B)/$(1)/libfxref.a $(B)/$(1)/libfixel.a
	$(HOST_CXX) $(2) -o $$@ $$< $(B)/$(1)/libfxref.a $(B)/$(1)/libfixel.a $$(LDLIBS_$(1)_$$*) $$(LDLIBS_$$*) -lgtest -lgtest_main -pthread
-include $$(REF_OBJS_$(1):.o=.d) $$(UNIT_NAMES:%=$(B)/$(1)/tests/%.d)
endef

$(eval $(call test_profile,host,$(HOST_OPT)))
$(eval $(call test_profile,san,$(SAN_OPT)))
$(eval $(call test_profile,host-nofast,$(HOST_OPT) $(FX_NO_FAST_FORMS)))

HOST_TESTS := $(UNIT_NAMES:%=$(B)/host/tests/%)
SAN_TESTS := $(filter-out $(SAN_SKIP:%=$(B)/san/tests/%),$(UNIT_NAMES:%=$(B)/san/tests/%))
.SECONDARY: $(UNIT_NAMES:%=$(B)/host/tests/%.o) $(UNIT_NAMES:%=$(B)/san/tests/%.o)

ALL_BUILDS += $(HOST_TESTS) $(SAN_TESTS)
# The suites of the set-up, the vertex stage and the fill again on the core without its fast
# forms (FX_NO_FAST_FORMS, mk/core.mk: FX_CONFIG_FAST_PATHS=0, FX_CONFIG_FAST_TRANSFORM=0):
# the general forms alone must pass them as the fast ones do.
NOFAST_UNIT_NAMES := test_conformance_bands test_conformance_coverage test_conformance_depth \
  test_conformance_extreme test_conformance_gouraud test_conformance_nearplane \
  test_conformance_watertight test_exact_mode test_mesa_coverage test_pipeline_clip \
  test_pipeline_draw test_pipeline_halves test_pipeline_project test_pipeline_render \
  test_raster_extreme test_raster_formats test_raster_setup_fast test_raster_setup_halves \
  test_texture_conformance
NOFAST_TESTS := $(NOFAST_UNIT_NAMES:%=$(B)/host-nofast/tests/%)
.SECONDARY: $(NOFAST_UNIT_NAMES:%=$(B)/host-nofast/tests/%.o)
ALL_BUILDS += $(NOFAST_TESTS)
CHECK_SCRIPTS := $(sort $(wildcard tests/checks/*.sh))
TEST_SUITES += $(HOST_TESTS:%=--gtest %) $(SAN_TESTS:%=--gtest %) $(NOFAST_TESTS:%=--gtest %) \
               $(CHECK_SCRIPTS:%=--check %) --pytest tests/python

# Conformance suites (oracle helper): Mesa llvmpipe through OSMesa as the independent reference.
LDLIBS_test_mesa_coverage := -lOSMesa
LDLIBS_test_asset_draw := -lstb  # stb_image_write: the synthetic models' PNG textures

# The runner's own tests (tests/python/test_run_tests.py) drive a small GoogleTest binary:
# a test fixture, not a program of the project, so not in $(B)/bin.
$(B)/host/probe/gtest-probe: tests/tools/gtest_probe.cpp
	@mkdir -p $(@D)
	$(HOST_CXX) $(HOST_OPT) $(TEST_CXXFLAGS) -o $@ $< -lgtest_main -lgtest -pthread
$(B)/host/probe/gtest-probe-empty: tests/tools/gtest_probe.cpp
	@mkdir -p $(@D)
	$(HOST_CXX) $(HOST_OPT) $(TEST_CXXFLAGS) -DGTEST_PROBE_EMPTY -o $@ $< -lgtest_main -lgtest -pthread
ALL_BUILDS += $(B)/host/probe/gtest-probe $(B)/host/probe/gtest-probe-empty

# The model viewer's float reference (tests/tools/fixel_ref_render.cpp): tinygltf + GLM + the
# oracle, for tests/python/test_fixel_sim_model.py. A test fixture, not a program of the project.
$(B)/host/tools/fixel-ref-render: tests/tools/fixel_ref_render.cpp $(B)/host/libfxref.a
	@mkdir -p $(@D)
	$(HOST_CXX) $(HOST_OPT) $(TEST_CXXFLAGS) -o $@ $< $(B)/host/libfxref.a $(IMPORTER_LIBS) -lstb
ALL_BUILDS += $(B)/host/tools/fixel-ref-render
# tests/unit/test_viewer_app.cpp: the viewer app through the driver and the emulated panel.
$(foreach p,host san,$(eval LDLIBS_$(p)_test_viewer_app := $(B)/$(p)/libfxapps.a $(B)/$(p)/libfxemu.a $(B)/$(p)/libfxdrivers.a $(B)/$(p)/libfixel.a))
$(B)/host/tests/test_viewer_app: $(B)/host/libfxapps.a $(B)/host/libfxemu.a $(B)/host/libfxdrivers.a
$(B)/san/tests/test_viewer_app: $(B)/san/libfxapps.a $(B)/san/libfxemu.a $(B)/san/libfxdrivers.a
