"""The ``expensive`` marker: slow tests (campaigns, thesis-sized runs) stay out of the default run.

``pytest`` skips them; ``pytest -m expensive`` (or ``KEEPOUT_EXPENSIVE=1 pytest``) runs them,
and any other ``-m`` expression that names the marker decides for itself.
"""

import os

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "expensive: slow; run with `pytest -m expensive`")


def pytest_collection_modifyitems(config, items):
    if "expensive" in (config.option.markexpr or "") or os.environ.get("KEEPOUT_EXPENSIVE") == "1":
        return
    skip = pytest.mark.skip(reason="expensive: run with `pytest -m expensive`")
    for item in items:
        if "expensive" in item.keywords:
            item.add_marker(skip)
