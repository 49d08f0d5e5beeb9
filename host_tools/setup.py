"""Builds fixel._gltf, the glTF importer extension (C++ on tinygltf, GLM and pybind11).

The project metadata lives in pyproject.toml; this file only adds the extension module, so
`pip install -e host_tools` (scripts/bootstrap.sh) compiles it. The C++ sources are in
importer/; pybind11's headers come from Debian's pybind11-dev, or from the pybind11 package
when it is installed, and tinygltf's flags from pkg-config.
"""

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

setup(ext_modules=[gltf])
