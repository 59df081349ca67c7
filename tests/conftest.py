"""Shared, seeded fixtures (tests/ mirrors weld_robot/)."""
import numpy as np
import pytest

from weld_robot.dynamics import RobotDynamics
from weld_robot.params import load_params


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def dyn(params):
    return RobotDynamics(params)


@pytest.fixture
def rng():
    return np.random.default_rng(20240517)


def random_configuration(rng: np.random.Generator, dyn: RobotDynamics, scale: float = 0.8) -> np.ndarray:
    """A configuration drawn uniformly inside ``scale`` times the joint limits, rad."""
    return scale * rng.uniform(dyn.arm.q_lower, dyn.arm.q_upper)
