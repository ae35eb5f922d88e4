"""Runs shared by the fault-injection suite: the uninterrupted reference, and a run killed
after trial 2 (checkpoint at 2, three lines of log) that each test copies and damages."""

import pytest
from fault_kit import killed_run, train


@pytest.fixture(scope="session")
def reference(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reference") / "run"
    train(folder)
    return folder


@pytest.fixture(scope="session")
def killed_template(tmp_path_factory):
    return killed_run(tmp_path_factory.mktemp("killed") / "run")


@pytest.fixture
def killed(killed_template, tmp_path):
    """A fresh copy of the killed run, to damage."""
    from fault_kit import copy_run

    return copy_run(killed_template, tmp_path / "run")
