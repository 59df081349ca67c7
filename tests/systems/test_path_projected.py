"""PathProjectedRobot and ReducedFlexibleStructure, each in a small diagram, against independent
computations: forward kinematics and inverse dynamics, and the full model's first mode."""
import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from weld_robot.along_path.stepping import tabulate
from weld_robot.flex.modal import natural_modes
from weld_robot.systems.diagrams import add_parts
from weld_robot.systems.path_projected import RIGID_PARTS, TORCH_PARTS, PathProjectedRobot, ReducedFlexibleStructure
from weld_robot.systems.path_timing import add_sampled_path_timing
from weld_robot.evaluation.simulate import simulate
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.profile import PiecewiseProfile


class Held(PiecewiseProfile):
    """At rest at s0 for T s."""

    def __init__(self, s0: float, T: float) -> None:
        self.q0 = self.q1 = s0
        self.breaks, self.coeffs = np.array([0.0, T]), np.array([[s0, 0.0, 0.0, 0.0]])


def test_path_projected_robot_is_the_robot_on_the_path(paper_plan):
    """At logged instants: q puts the torch on the path at s(t); J v is the path's twist; the
    motor torques and power are RobotDynamics' inverse dynamics at (q, v, a)."""
    ev = paper_plan
    law = DoubleS(0.0, ev.length, 0.044, 0.037, 0.045)
    b = DiagramBuilder()
    path = add_sampled_path_timing(b, [law], 0.25, 1)
    robot = b.AddSystem(PathProjectedRobot(ev.tables.rigid, 1))
    b.Connect(path["path_samples"], robot.GetInputPort("path_samples"))
    parts = add_parts(b, "rigid_motion_parts", robot.GetOutputPort("rigid_motion"), RIGID_PARTS)
    logs = {n: LogVectorOutput(port, b, 0.25) for n, port in parts.items()}
    logs["s"] = LogVectorOutput(path["s"], b, 0.25)
    logs["sdot"] = LogVectorOutput(path["sdot"], b, 0.25)
    sim = Simulator(b.Build())
    sim.AdvanceTo(law.duration)
    d = {n: lg.FindLog(sim.get_context()).data().T for n, lg in logs.items()}
    dyn = ev.dyn
    ref = dyn.drive_torques(d["q"], d["v"], d["a"])
    np.testing.assert_allclose(d["motor_torque"], ref.motor, atol=1e-6 * np.abs(ref.motor).max())
    np.testing.assert_allclose(d["motor_power"], ref.power, atol=1e-6 * np.abs(ref.power).max())
    # q(s) is linear between grid points 0.5 mm apart: O(h^2 q'') ~ 1e-8 m of torch position
    for q, v, s, sd in zip(d["q"], d["v"], d["s"][:, 0], d["sdot"][:, 0]):
        ctx = dyn.context(q)
        np.testing.assert_allclose(dyn.arm.pose(ctx).translation(), ev.path.position(s), atol=1e-7)
        _, _, V, _ = ev.path.evaluate(s, sd, 0.0)
        np.testing.assert_allclose(dyn.arm.jacobian(ctx) @ v, V, atol=1e-5 * max(1e-3, np.abs(V).max()))


def test_reduced_structure_rings_at_the_full_models_first_mode(paper_plan):
    """Released from the Ritz model's first mode at the path's end and held there, the reduced
    structure's torch rings at the full 132-DOF model's first frequency and decays at its modal
    damping ratio (phi^T C phi / 2 omega)."""
    ev = paper_plan
    ft = tabulate(ev.tables.flex.reduced, 0.005)                 # logged every 5 ms
    L = ev.length
    S = ev.flex_model.matrices(ev.tables.rigid.q[-1])
    f_full, phi = natural_modes(S.M, S.K, 1)
    zeta_full = float(phi[:, 0] @ S.C @ phi[:, 0] / (4 * np.pi * f_full[0]))
    V = ft.basis
    y0 = np.linalg.lstsq(V, phi[:, 0] * 1e-3, rcond=None)[0]         # 1e-3 of the mass-normalised mode
    b = DiagramBuilder()
    flex = b.AddSystem(ReducedFlexibleStructure(ft, 1))
    path = add_sampled_path_timing(b, [Held(L, 4.0)], ft.step, 1)
    for name in ("path_samples", "laws"):
        b.Connect(path[name], flex.GetInputPort(name))
    parts = add_parts(b, "torch_parts", flex.GetOutputPort("torch"), TORCH_PARTS)
    log = LogVectorOutput(parts["torch_vibration"], b, ft.step)
    sim = Simulator(b.Build())
    sim.Initialize()
    ctx = flex.GetMyMutableContextFromRoot(sim.get_mutable_context())
    ctx.get_mutable_discrete_state(0).SetFromVector(np.r_[y0, np.zeros(2 * ft.r)])
    sim.AdvanceTo(4.0)
    t = log.FindLog(sim.get_context()).sample_times()[1:]      # [0]: logged before the release
    x = log.FindLog(sim.get_context()).data().T[1:]
    sig = x[:, np.argmax(np.abs(x[:, :3]).max(axis=0))]
    # frequency from the zero crossings, damping from the decay of the peaks
    k = np.flatnonzero(np.sign(sig[1:]) != np.sign(sig[:-1]))
    t0 = t[k] - sig[k] * (t[k + 1] - t[k]) / (sig[k + 1] - sig[k])
    f_meas = (len(t0) - 1) / (2 * (t0[-1] - t0[0]))
    peaks = np.array([np.abs(sig[a:b]).max() for a, b in zip(k[:-1], k[1:])])
    periods = np.arange(len(peaks)) / 2
    zeta_meas = -np.polyfit(periods, np.log(peaks), 1)[0] / (2 * np.pi)
    assert f_meas == pytest.approx(f_full[0], rel=2e-3)
    assert zeta_meas == pytest.approx(zeta_full, rel=0.05)


def test_a_batch_steps_each_candidate_as_alone(paper_plan):
    """Three candidates in one structure give, sample for sample and bit for bit, what each
    gives alone (each has its own timing source; the batched products are per candidate)."""
    ev = paper_plan
    laws = [DoubleS(0.0, ev.length, *x) for x in ((0.035, 0.036, 0.016), (0.044, 0.037, 0.045),
                                                   (0.029, 0.016, 0.014))]
    batch = simulate(ev, laws)
    for law, rec in zip(laws, batch):
        alone = simulate(ev, [law])[0]
        assert len(rec.t) == len(alone.t)
        for name in ("q", "motor_power", "torch_total", "torch_vibration", "torch_quasi_static"):
            np.testing.assert_array_equal(getattr(rec, name), getattr(alone, name))
