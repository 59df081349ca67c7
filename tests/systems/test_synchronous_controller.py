import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from weld_robot.scenario.schema import ControllerConfig
from weld_robot.systems.path_timing import add_path_timing
from weld_robot.systems.pose_path import PosePath
from weld_robot.systems.synchronous_controller import SynchronousController
from weld_robot.trajectory.double_s import DoubleS

from conftest import P0, PF


def run_controller(dyn, law, path, q0, config, t_end, log_period=None):
    b = DiagramBuilder()
    timing = add_path_timing(b, [law])
    pp = b.AddSystem(PosePath(path))
    ctl = b.AddSystem(SynchronousController(dyn.arm, config, q0))
    b.Connect(timing["path_state"], pp.GetInputPort("path_state"))
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        b.Connect(pp.GetOutputPort(name), ctl.GetInputPort(name))
    period = log_period or config.period
    log = LogVectorOutput(ctl.GetOutputPort("torch_error"), b, period)
    cmd = LogVectorOutput(ctl.GetOutputPort("position_command"), b, period)
    vel = LogVectorOutput(ctl.GetOutputPort("velocity_command"), b, period)
    acc = LogVectorOutput(ctl.GetOutputPort("acceleration_command"), b, period)
    d = b.Build()
    sim = Simulator(d)
    sim.AdvanceTo(t_end)
    ctx = sim.get_context()
    return (log.FindLog(ctx).sample_times(), log.FindLog(ctx).data().T,
            cmd.FindLog(ctx).data().T, vel.FindLog(ctx).data().T, acc.FindLog(ctx).data().T)


@pytest.fixture(scope="module")
def arc(paper_task):
    return paper_task.path


def test_on_the_path_the_torch_error_stays_below_a_micrometre(dyn, params, arc):
    law = DoubleS(0, arc.length, 0.044, 0.037, 0.045)   # scheme A, the fastest
    t, e, cmd, _, _ = run_controller(dyn, law, arc, P0, ControllerConfig(), law.duration + 0.5)
    assert np.linalg.norm(e[:, 3:], axis=1).max() < 1e-6
    assert np.linalg.norm(e[:, :3], axis=1).max() < 1e-6
    np.testing.assert_allclose(cmd[-1], PF, atol=1e-6)   # ends at P_f


def test_error_decays_at_the_rate_kp_sets(dyn, params, arc):
    """Started 5 mm and 2 deg off the path: |e(t)| = |e(0)| exp(-kp t)."""
    X0 = dyn.arm.pose(dyn.arm.context(P0))
    off = RigidTransform(RotationMatrix.MakeZRotation(np.radians(2.0)) @ X0.rotation(),
                         X0.translation() + np.array([0.003, 0.004, 0.0]))
    q_off = dyn.arm.ik(off, P0)
    law = DoubleS(0, arc.length, 0.044, 0.037, 0.045)
    for kp in (5.0, 20.0):
        cfg = ControllerConfig(kp=kp, kv=kp, period=0.001)
        t, e, _, _, _ = run_controller(dyn, law, arc, q_off, cfg, 0.6)
        pos, rot = np.linalg.norm(e[:, 3:], axis=1), np.linalg.norm(e[:, :3], axis=1)
        assert pos[0] == pytest.approx(0.005, rel=1e-6) and rot[0] == pytest.approx(np.radians(2), rel=1e-3)
        k = (t > 0.05) & (pos > 1e-8)
        rate_p = -np.polyfit(t[k], np.log(pos[k]), 1)[0]
        rate_r = -np.polyfit(t[k], np.log(rot[k]), 1)[0]
        assert rate_p == pytest.approx(kp, rel=0.02)
        assert rate_r == pytest.approx(kp, rel=0.02)


def test_commands_are_consistent_derivatives(dyn, params, arc):
    """Between updates the commands are one polynomial: the commanded velocity is the derivative of
    the commanded position and the acceleration that of the velocity (checked by centred
    differences that do not straddle an update).  At an update the velocity takes the CLIK's
    small correction: the position stays continuous."""
    law = DoubleS(0, arc.length, 0.044, 0.037, 0.045)
    cfg = ControllerConfig(period=0.002)
    t, _, q, qd, acc = run_controller(dyn, law, arc, P0, cfg, 3.0, log_period=0.0005)
    phase = np.round(t / 0.0005).astype(int) % 4              # 0: an update instant
    dq, dqd = np.gradient(q, t, axis=0), np.gradient(qd, t, axis=0)
    # (phases 1 and 3 difference across an update instant's sample: q must be continuous there)
    inside = (phase != 0) & (np.arange(len(t)) > 0) & (np.arange(len(t)) < len(t) - 1)
    np.testing.assert_allclose(dq[inside], qd[inside], atol=1e-12 + 1e-9 * np.abs(qd).max())
    middle = phase == 2                                        # both neighbours in the same period
    np.testing.assert_allclose(dqd[middle], acc[middle], atol=1e-9 * np.abs(acc).max())
    jumps = np.abs(qd[phase == 0][1:] - (qd[phase == 3] + 0.0005 * acc[phase == 3])[:len(qd[phase == 0]) - 1])
    assert jumps.max() < 1e-3 * np.abs(qd).max()
