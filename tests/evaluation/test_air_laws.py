"""An air move's limits scaled until Eq 58's torques hold, on the paper's robot (drive 5's and 6's
torques bind well below the joints' velocity limits)."""
import numpy as np
import pytest

from weld_robot.evaluation.air_laws import air_law, feasible_at, limits_at, torque_scale
from weld_robot.evaluation.moves import drive_results, joint_move_plan
from weld_robot.flex.model import FlexModel
from weld_robot.scenario import PAPER_PROGRAM, SteppingSettings, TableSettings, load_scenario
from weld_robot.task import build_task
from weld_robot.trajectory.double_s import DoubleS


@pytest.fixture(scope="module")
def move():
    s = load_scenario(PAPER_PROGRAM)
    task = build_task(s)
    plan = joint_move_plan(task, FlexModel(task.dyn, task.structure), np.array(s.program.home),
                           np.array(s.program.welds[0].start), TableSettings(grid=41, flex_grid=5),
                           SteppingSettings(flex_step=1.28, samples=16))
    return plan, np.array(s.limits.jerk)


def test_the_scale_holds_the_torques_at_their_limit(move):
    plan, jerk = move
    k_v, k_a, k_j = torque_scale(plan, jerk)
    assert 0 < k_v < 1 and 0 < k_a <= 1 and k_j == 1.0          # the joints' own limits break a torque
    law = air_law(plan, "ruckig", (k_v, k_a, k_j), jerk)
    g = drive_results(plan, [law])[0]["constraints"]
    assert max(g.values()) <= 0 and g["torque"] > -0.01          # within 1 % of a torque limit
    for faster in ((k_v * 1.02, k_a, 1.0), (k_v, min(1.0, k_a * 1.02), 1.0)):
        if faster != (k_v, k_a, 1.0):
            trial = DoubleS(0.0, plan.path.length, *limits_at(plan, faster, jerk))
            r = drive_results(plan, [trial])[0]
            assert not r["feasible"] or trial.duration >= law.duration - 1e-9


def test_a_law_that_breaks_a_torque_is_slowed_until_it_holds(move):
    plan, jerk = move
    scale, law = feasible_at(plan, "zv_double_s", (1.0, 1.0, 1.0), jerk)
    assert scale[0] < 1.0 and scale[0] == pytest.approx(scale[1])    # one common factor
    assert drive_results(plan, [law])[0]["feasible"]
