"""Builds the extension modules of the fixel package:

- fixel._gltf, the glTF importer (C++ on tinygltf, GLM and pybind11). The C++ sources are in
  importer/; pybind11's headers come from Debian's pybind11-dev, or from the pybind11
  package when it is installed, and tinygltf's flags from pkg-config.
- fixel._board, the board's .fxa loader for `fixel inspect`: firmware/core/src/asset/*.c
  as they are, with the C glue board/fx_board_py.c.

The project metadata lives in pyproject.toml; this file only adds the extension modules, so
`pip install -e host_tools` (scripts/bootstrap.sh) compiles them. FIXEL_EXTENSIONS=board (or
gltf) builds just that one (the Makefile rebuilds each when its own sources change).
"""

import glob
import os
import shlex
import subprocess

from setuptools import Extension, setup

HERE = os.path.dirname(os.path.abspath(__file__))


def pkg_config(*args):
    try:
        out = subprocess.run(["pkg-config", *args, "tinygltf"], check=True, capture_output=True, text=True)
        return shlex.split(out.stdout)
    except (OSError, subprocess.CalledProcessError):
        return ["-ltinygltf"] if "--libs" in args else []


def pybind11_includes():
    try:
        import pybind11  # noqa: PLC0415 (optional: Debian's headers are in /usr/include)
        return [pybind11.get_include()]
    except ImportError:
        return []


gltf = Extension(
    "fixel._gltf",
    sources=["importer/fx_gltf_import.cpp", "importer/fx_gltf_py.cpp"],
    depends=["importer/fx_gltf_import.h"],
    include_dirs=["importer"] + pybind11_includes(),
    language="c++",
    extra_compile_args=["-std=c++17", "-O2", "-fvisibility=hidden", "-Wall", "-Wextra"]
    + pkg_config("--cflags"),
    extra_link_args=pkg_config("--libs"),
)

# Absolute paths: the objects of sources outside this folder then stay inside build_temp.
CORE = os.path.normpath(os.path.join(HERE, "..", "firmware", "core"))
board = Extension(
    "fixel._board",
    sources=["board/fx_board_py.c"] + sorted(glob.glob(os.path.join(CORE, "src", "asset", "*.c"))),
    depends=sorted(glob.glob(os.path.join(CORE, "src", "asset", "*.h")) +
                   glob.glob(os.path.join(CORE, "include", "fixel", "*.h"))),
    include_dirs=[os.path.join(CORE, "include"), os.path.join(CORE, "src")],
    extra_compile_args=["-std=c99", "-O2", "-fvisibility=hidden", "-Wall", "-Wextra", "-Werror"],
)

EXTENSIONS = {"gltf": gltf, "board": board}
wanted = os.environ.get("FIXEL_EXTENSIONS", ",".join(EXTENSIONS)).split(",")
setup(ext_modules=[EXTENSIONS[name] for name in wanted if name])
