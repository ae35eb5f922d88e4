"""Packaging: the ``py.typed`` marker (PEP 561) ships with the package, so type checkers
read keepout's hints when it is installed from a wheel."""

import tomllib
from importlib.resources import files
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_py_typed_marker_is_package_data():
    assert (files("keepout") / "py.typed").is_file()
    package_data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]
    assert "py.typed" in package_data["keepout"]
