"""The ``expensive`` marker: thesis-sized runs, skipped unless KEEPOUT_EXPENSIVE=1."""

import os

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "expensive: long run, skipped unless "
                            "KEEPOUT_EXPENSIVE=1")


def pytest_collection_modifyitems(config, items):
    if os.environ.get("KEEPOUT_EXPENSIVE") == "1":
        return
    skip = pytest.mark.skip(reason="expensive: set KEEPOUT_EXPENSIVE=1 to run")
    for item in items:
        if "expensive" in item.keywords:
            item.add_marker(skip)
