"""The ringing after a stop in closed form, held to the fast diagram's own hold and to the matrix
exponential of the frozen structure at the path's end."""
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm

from weld_robot.evaluation.moves import joint_move_plan, stop_states
from weld_robot.evaluation.plan import law_on
from weld_robot.evaluation.simulate import evaluate
from weld_robot.along_path.free_decay import free_response
from weld_robot.flex.model import FlexModel
from weld_robot.scenario import SteppingSettings, TableSettings
from weld_robot.task import build_task

SCENARIO = Path(__file__).resolve().parents[2] / "models" / "six_r_program.yaml"


@pytest.fixture(scope="module")
def move():
    task = build_task(SCENARIO)
    q_a = np.array(task.scenario.program.home)
    q_b = np.array(task.scenario.program.welds[0].start)
    plan = joint_move_plan(task, FlexModel(task.dyn, task.structure), q_a, q_b, TableSettings(grid=31, flex_grid=7),
                           SteppingSettings(flex_step=0.32, samples=16, ringing=False))   # no windows cutting pieces
    # durations of whole steps: the delayed laws' pieces fall where the undelayed ones' do (delays of
    # whole steps), so the two runs step the same pieces and agree to rounding
    laws = [law_on(plan, "quintic", duration=0.64), law_on(plan, "quintic", duration=0.96)]
    return plan, laws


def test_closed_form_is_the_fast_diagrams_hold(move):
    plan, laws = move
    ringing = free_response(plan.tables.flex, stop_states(plan, laws))
    for c, law in enumerate(laws):
        _, rec = evaluate(plan, [law], hold=1.0)[0]
        after = rec.t > law.duration + 1e-9
        theirs = rec.torch_vibration[after, :3]
        mine = ringing.at(rec.t[after] - law.duration)[c]
        assert np.abs(theirs).max() > 1e-7                     # it rings
        assert np.abs(mine - theirs).max() < 1e-8 * np.abs(theirs).max()


def test_closed_form_is_the_matrix_exponential_of_the_end(move):
    """x' = A x with the condensed M, C, K at the path's end (A built here, not from the tables'
    modal decomposition): y(t) = [I 0] expm(A t) x0, the torch T y."""
    plan, laws = move
    flex = plan.tables.flex
    states = stop_states(plan, laws)
    red = flex.reduced
    m, r = flex.r, red.K.shape[1]
    M, C, K = red.M[-1], red.C[-1], red.K[-1]
    if m < r:
        Psi = np.vstack([np.eye(m), -np.linalg.solve(K[m:, m:], K[m:, :m])])
        M, C, K = (Psi.T @ X @ Psi for X in (M, C, K))
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    ringing = free_response(flex, states)
    for c in range(len(laws)):
        x0 = np.r_[states[c, :m] + states[c, 2 * m:], states[c, m:2 * m]]
        for t in (0.0, 0.013, 0.1, 0.37):
            y = (expm(A * t) @ x0)[:m]
            assert np.allclose(ringing.at([t])[c, 0], flex.torch[-1, :3] @ y, rtol=1e-6, atol=1e-12)
    bound = ringing.bound(np.array([0.0, 0.2]))
    assert np.all(bound[:, 0] >= np.linalg.norm(ringing.at([0.0])[:, 0], axis=1))
    assert np.all(bound[:, 1] < bound[:, 0])
