"""Shared pytest fixtures."""

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
# Ray in the tests: a local instance on 127.0.0.1 only (robotplay.parallel sets it for its
# own local instances; this covers every process the tests start), no usage reports.
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
os.environ["RAY_USAGE_STATS_ENABLED"] = "0"


@pytest.fixture(scope="session")
def default_scenario():
    from diagrams.scenario import load_scenario

    return load_scenario()
