"""Build the one compiled extension: ruckig's trapezoid for numba kernels.

Everything else lives in pyproject.toml. The extension links the static ruckig library and
headers that the ruckig wheel ships (pinned in pyproject's build requirements), so building
needs only a C++17 compiler.
"""

from importlib.metadata import distribution

from setuptools import Extension, setup


def ruckig_paths() -> tuple[str, str]:
    """The ruckig wheel's include folder and static library, as installed for the build."""
    wheel = distribution("ruckig")
    archives = [f for f in wheel.files or () if f.name == "libruckig.a"]
    if not archives:
        raise RuntimeError("the installed ruckig wheel ships no libruckig.a to link against")
    return str(wheel.locate_file("include")), str(wheel.locate_file(archives[0]))


include, archive = ruckig_paths()
setup(
    ext_modules=[
        Extension(
            "keepout.control._ruckig",
            sources=["keepout/control/_ruckig.cpp"],
            include_dirs=[include],
            extra_objects=[archive],
            extra_compile_args=["-std=c++17", "-O2"],
            language="c++",
        )
    ]
)
