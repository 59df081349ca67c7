import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from weld_robot.config import ControllerConfig
from weld_robot.profiles import DoubleS
from weld_robot.report import task_arc
from weld_robot.systems.pose_path import PosePath, make_profile_source
from weld_robot.systems.synchronous_controller import SynchronousController


def run_controller(dyn, law, path, q0, config, t_end):
    b = DiagramBuilder()
    src = b.AddSystem(make_profile_source(law, hold=1.0))
    pp = b.AddSystem(PosePath(path))
    ctl = b.AddSystem(SynchronousController(dyn.arm, config, q0))
    b.Connect(src.get_output_port(), pp.GetInputPort("s"))
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        b.Connect(pp.GetOutputPort(name), ctl.GetInputPort(name))
    log = LogVectorOutput(ctl.GetOutputPort("torch_error"), b, config.period)
    cmd = LogVectorOutput(ctl.GetOutputPort("state_command"), b, config.period)
    acc = LogVectorOutput(ctl.GetOutputPort("acceleration_command"), b, config.period)
    d = b.Build()
    sim = Simulator(d)
    sim.AdvanceTo(t_end)
    ctx = sim.get_context()
    return (log.FindLog(ctx).sample_times(), log.FindLog(ctx).data().T,
            cmd.FindLog(ctx).data().T, acc.FindLog(ctx).data().T)


@pytest.fixture(scope="module")
def arc(dyn):
    return task_arc(dyn)


def test_on_the_path_the_torch_error_stays_below_a_micrometre(dyn, params, arc):
    law = DoubleS(0, arc.length, 0.044, 0.037, 0.045)   # scheme A, the fastest
    t, e, cmd, _ = run_controller(dyn, law, arc, params.task.q_start, ControllerConfig(), law.duration + 0.5)
    assert np.linalg.norm(e[:, 3:], axis=1).max() < 1e-6
    assert np.linalg.norm(e[:, :3], axis=1).max() < 1e-6
    np.testing.assert_allclose(cmd[-1, :6], params.task.q_end, atol=1e-6)   # ends at P_f


def test_error_decays_at_the_rate_kp_sets(dyn, params, arc):
    """Started 5 mm and 2 deg off the path: |e(t)| = |e(0)| exp(-kp t)."""
    X0 = dyn.arm.pose(params.task.q_start)
    off = RigidTransform(RotationMatrix.MakeZRotation(np.radians(2.0)) @ X0.rotation(),
                         X0.translation() + np.array([0.003, 0.004, 0.0]))
    q_off = dyn.arm.ik(off, params.task.q_start)
    law = DoubleS(0, arc.length, 0.044, 0.037, 0.045)
    for kp in (5.0, 20.0):
        cfg = ControllerConfig(kp=kp, kv=kp, period=0.001)
        t, e, _, _ = run_controller(dyn, law, arc, q_off, cfg, 0.6)
        pos, rot = np.linalg.norm(e[:, 3:], axis=1), np.linalg.norm(e[:, :3], axis=1)
        assert pos[0] == pytest.approx(0.005, rel=1e-6) and rot[0] == pytest.approx(np.radians(2), rel=1e-3)
        k = (t > 0.05) & (pos > 1e-8)
        rate_p = -np.polyfit(t[k], np.log(pos[k]), 1)[0]
        rate_r = -np.polyfit(t[k], np.log(rot[k]), 1)[0]
        assert rate_p == pytest.approx(kp, rel=0.02)
        assert rate_r == pytest.approx(kp, rel=0.02)


def test_commanded_acceleration_is_the_derivative_of_the_velocity(dyn, params, arc):
    law = DoubleS(0, arc.length, 0.044, 0.037, 0.045)
    cfg = ControllerConfig(period=0.001)
    t, _, cmd, acc = run_controller(dyn, law, arc, params.task.q_start, cfg, 3.0)
    qd = cmd[:, 6:]
    fd = np.gradient(qd, t, axis=0)
    np.testing.assert_allclose(acc[5:-5], fd[5:-5], atol=2e-5)
