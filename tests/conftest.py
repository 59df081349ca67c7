"""Shared, seeded fixtures (tests/ mirrors weld_robot/)."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))   # `from conftest import ...` in subfolders

from weld_robot.robot.dynamics import RobotDynamics, weld_robot_dynamics  # noqa: E402
from weld_robot.robot.params import load_params  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def dyn(params):
    return weld_robot_dynamics(params)


@pytest.fixture(scope="session")
def evaluator():
    """The default evaluator (path tables of the paper's task); built once per session."""
    from weld_robot.evaluation.evaluator import CandidateEvaluator
    return CandidateEvaluator()


@pytest.fixture
def rng():
    return np.random.default_rng(20240517)


def random_configuration(rng: np.random.Generator, dyn: RobotDynamics, scale: float = 0.8) -> np.ndarray:
    """A configuration drawn uniformly inside ``scale`` times the joint limits, rad."""
    return scale * rng.uniform(dyn.arm.q_lower, dyn.arm.q_upper)
