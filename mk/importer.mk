# The glTF importer (host C++17 on tinygltf + GLM): the one parser, used twice —
#   $(B)/<profile>/libfxgltf.a  for C++ host programs and tests (link $(IMPORTER_LIBS) too);
#   host_tools/fixel/_gltf*.so  the Python extension fixel._gltf, built in place by
#                               host_tools/setup.py (also what `pip install -e` runs).

IMPORTER_SRCS := $(wildcard host_tools/importer/fx_gltf_import.cpp)
IMPORTER_CXXFLAGS := -std=c++17 -Wall -Wextra -Wpedantic -Werror -fPIC $(shell pkg-config --cflags tinygltf 2>/dev/null)
IMPORTER_LIBS := $(shell pkg-config --libs tinygltf 2>/dev/null || echo -ltinygltf)

# $(call importer_profile,PROFILE,FLAGS): $(B)/PROFILE/libfxgltf.a
define importer_profile
$(B)/$(1)/importer/%.o: host_tools/importer/%.cpp
	@mkdir -p $$(@D)
	$(HOST_CXX) $(2) $(IMPORTER_CXXFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/libfxgltf.a: $(IMPORTER_SRCS:host_tools/importer/%.cpp=$(B)/$(1)/importer/%.o)
	@rm -f $$@
	ar rcs $$@ $$^
-include $(IMPORTER_SRCS:host_tools/importer/%.cpp=$(B)/$(1)/importer/%.d)
endef
$(eval $(call importer_profile,host,$(HOST_OPT)))
$(eval $(call importer_profile,san,$(SAN_OPT)))

# The Python extension: rebuilt in place whenever an importer source or setup.py changes
# (the bootstrap stamp only watches bootstrap.sh, apt-packages.txt and pyproject.toml).
PY_EXT_SUFFIX := $(shell $(PY) -c "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))" 2>/dev/null)
GLTF_PYEXT := host_tools/fixel/_gltf$(PY_EXT_SUFFIX)
$(GLTF_PYEXT): $(wildcard host_tools/importer/*.cpp host_tools/importer/*.h) host_tools/setup.py
	@mkdir -p $(B)/importer/pyext
	cd host_tools && FIXEL_EXTENSIONS=gltf ../$(PY) setup.py -q build_ext --inplace --force --build-temp ../$(B)/importer/pyext
	@touch $@

# Importer unit tests link the importer of their own profile.
$(B)/host/tests/test_importer: $(B)/host/libfxgltf.a
$(B)/host/tests/test_importer: LDLIBS_test_importer := $(B)/host/libfxgltf.a $(IMPORTER_LIBS)
$(B)/san/tests/test_importer: $(B)/san/libfxgltf.a
$(B)/san/tests/test_importer: LDLIBS_test_importer := $(B)/san/libfxgltf.a $(IMPORTER_LIBS)

IMPORTER_BUILDS := $(B)/host/libfxgltf.a $(GLTF_PYEXT)
ALL_BUILDS += $(IMPORTER_BUILDS)
TOOLS += $(GLTF_PYEXT)

.PHONY: importer
importer: $(IMPORTER_BUILDS) ## the glTF importer: libfxgltf.a and the Python extension fixel._gltf
