"""One local Ray instance (2 CPUs) for the whole experiments test session: starting Ray
costs about ten seconds."""

import os

import pytest


@pytest.fixture(scope="session")
def ray_local():
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    import ray

    from keepout.experiments.runner import RayOptions, connect

    options = RayOptions(num_cpus=2, max_retries=2)
    connect(options)
    yield options
    ray.shutdown()
