"""Shared fixtures: the default scenario and stations built from it (the mesh cache is the user's)."""

from __future__ import annotations

import os

# Before numpy loads OpenBLAS: see icub_drake/__init__.py (threads only contend on these small matrices).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# Under pytest-xdist (`make test`) every core already runs a worker: torch's OpenMP threads, in the worker and
# in the commands and notebook kernels it starts (they inherit the environment), would only contend.
if os.environ.get("PYTEST_XDIST_WORKER"):
    os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture(scope="session")
def scenario():
    from icub_drake.config import load_scenario

    return load_scenario("default")


@pytest.fixture
def fresh_scenario():
    """A scenario the test may modify."""
    from icub_drake.config import load_scenario

    return load_scenario("default")


@pytest.fixture(scope="session")
def station(scenario):
    """One station with its camera, for tests that only evaluate it in their own contexts."""
    from icub_drake.station import build_station

    return build_station(scenario)


@pytest.fixture(scope="session")
def home_context(station):
    """A context of `station` with the arm commanded to (and at) home, no feedforward."""
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    return context
