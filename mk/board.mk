# fixel._board, the board's .fxa loader (firmware/core/src/asset/*.c as they are) as a Python
# extension for `fixel inspect`: host_tools/fixel/_board*.so, built in place by
# host_tools/setup.py (also what `pip install -e` runs), rebuilt whenever the loader's
# sources, the public headers or setup.py change. Apart from fixel._gltf (mk/importer.mk).

BOARD_PYEXT := host_tools/fixel/_board$(PY_EXT_SUFFIX)
BOARD_PYEXT_DEPS := host_tools/board/fx_board_py.c host_tools/setup.py \
  $(wildcard firmware/core/src/asset/*.c firmware/core/src/asset/*.h) \
  $(wildcard firmware/core/include/fixel/*.h)
$(BOARD_PYEXT): $(BOARD_PYEXT_DEPS)
	@mkdir -p $(B)/board/pyext
	cd host_tools && FIXEL_EXTENSIONS=board ../$(PY) setup.py -q build_ext --inplace --force \
	  --build-temp ../$(B)/board/pyext
	@touch $@

ALL_BUILDS += $(BOARD_PYEXT)

.PHONY: board-pyext
board-pyext: $(BOARD_PYEXT) ## the extension fixel._board: the board's .fxa loader for fixel inspect
