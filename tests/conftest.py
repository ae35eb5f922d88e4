"""The ``expensive`` marker: slow tests (campaigns, long runs) stay out of the default run.

``pytest`` skips them; ``pytest -m expensive`` runs only them, and any other ``-m``
expression that names the marker decides for itself.
"""

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "expensive: slow; run with `pytest -m expensive`")


def pytest_collection_modifyitems(config, items):
    if "expensive" in (config.option.markexpr or ""):
        return
    skip = pytest.mark.skip(reason="expensive: run with `pytest -m expensive`")
    for item in items:
        if "expensive" in item.keywords:
            item.add_marker(skip)
