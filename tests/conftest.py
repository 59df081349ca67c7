"""Shared, seeded fixtures (tests/ mirrors weld_robot/)."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))   # `from conftest import ...` in subfolders

from weld_robot.scenario import SteppingSettings  # noqa: E402
from weld_robot.robot.dynamics import RobotDynamics, weld_robot_dynamics  # noqa: E402
from weld_robot.robot.params import load_params  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
P0 = np.radians([0.0, 60.0, 0.0, 0.0, -60.0, 0.0])        # Sec 5.1's start pose
PF = np.radians([5.0, 45.0, 12.0, 15.0, -67.0, 0.0])       # and end pose


#: the fast diagram's fidelity that the step guard chooses for the paper's problem (80 ms, 8 Ritz
#: coordinates stepped; tests/evaluation/test_fidelity.py holds the guard to it): tests that run
#: the optimiser on the paper's problem take it rather than running the guard each time
QUICK = SteppingSettings(flex_step=1.28, log_every=1, samples=16, stepped=8, ringing=False)   # 80 ms pieces, Eq 57's


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def dyn(params):
    return weld_robot_dynamics(params)


@pytest.fixture(scope="session")
def paper_task():
    """The paper's task (models/paper_task.yaml) built: robot, structure, seam, limits."""
    from weld_robot.task import build_task
    return build_task(ROOT / "models" / "paper_task.yaml")


@pytest.fixture(scope="session")
def paper_plan():
    """The paper's task planned with the experiments' defaults (its path tables built once per
    session)."""
    from weld_robot.evaluation.plan import make_plan
    return make_plan()


@pytest.fixture
def rng():
    return np.random.default_rng(20240517)


def random_configuration(rng: np.random.Generator, dyn: RobotDynamics, scale: float = 0.8) -> np.ndarray:
    """A configuration drawn uniformly inside ``scale`` times the joint limits, rad."""
    return scale * rng.uniform(dyn.arm.q_lower, dyn.arm.q_upper)
