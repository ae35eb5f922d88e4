"""Build the one compiled extension: ruckig's trapezoid for numba kernels.

Everything else lives in pyproject.toml. The extension links the static ruckig library and
headers that the ruckig wheel ships (pinned in pyproject's build requirements), so building
needs only a C++17 compiler.
"""

import sys
from importlib.metadata import distribution

from setuptools import Extension, setup


def ruckig_paths() -> tuple[str, str]:
    """The ruckig wheel's include folder and static library, as installed for the build."""
    wheel = distribution("ruckig")
    names = ("libruckig.a", "ruckig.lib")
    archives = [f for f in wheel.files or () if f.name in names]
    if not archives:
        raise RuntimeError(
            "the installed ruckig distribution ships no static library (libruckig.a) to link "
            "keepout's ruckig bridge against; install ruckig from its PyPI wheel"
        )
    return str(wheel.locate_file("include")), str(wheel.locate_file(archives[0]))


include, archive = ruckig_paths()
# The archive's CMake interface also asks for C++20 and WITH_CLOUD_CLIENT. That switch only
# adds ruckig's waypoint (cloud) calculator to the class templates, which this file
# instantiates itself and never asks for intermediate waypoints; with it, the cloud code
# would need a newer libstdc++ than the archive's users may have. So it stays off. Hidden
# visibility (and, on Linux, the archive's symbols kept local) leaves one exported function.
unix = sys.platform != "win32"
setup(
    ext_modules=[
        Extension(
            "keepout.control._ruckig",
            sources=["keepout/control/_ruckig.cpp"],
            include_dirs=[include],
            extra_objects=[archive],
            extra_compile_args=["-std=c++17", "-O2", "-fvisibility=hidden"] if unix
            else ["/std:c++17", "/O2"],
            extra_link_args=["-Wl,--exclude-libs,ALL"] if sys.platform.startswith("linux")
            else [],
            language="c++",
        )
    ]
)
