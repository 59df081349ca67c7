"""The reference loop made stable by construction: the plant carries the drives' rotor inertia as
the fast diagram's dynamics do, the plant step resolves the servo loop, a discrete loop at that
step decays where one at the configured step would not, and the watch names a divergence."""
import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph

from weld_robot.robot.kinematics import load_arm_plant
from weld_robot.scenario import load_scenario
from weld_robot.systems.reference_loop import (LOOP_MARGIN, DivergenceError, DivergenceWatch, add_rotor_inertia,
                                               loop_step, servo_gains)
from weld_robot.task import build_task

from cli_helpers import SIX_R


@pytest.fixture(scope="module")
def task():
    return build_task(load_scenario(SIX_R))


def test_the_plant_carries_the_rotors_as_the_dynamics_do(task):
    """The 6R's URDF has no rotor data: its plant's mass matrix with add_rotor_inertia is
    RobotDynamics' (plant plus G^T diag(I_m i^2) G, added by its own route), at random poses."""
    dyn = task.dyn
    plant = load_arm_plant(dyn.model_file, gravity=dyn.gravity)
    bare = plant.CreateDefaultContext()
    add_rotor_inertia(plant, dyn)
    ctx = plant.CreateDefaultContext()
    rng = np.random.default_rng(2)
    for _ in range(3):
        q = rng.uniform(-1.5, 1.5, dyn.n)
        plant.SetPositions(ctx, q)
        plant.SetPositions(bare, q)
        np.testing.assert_allclose(plant.CalcMassMatrix(ctx), dyn.mass_matrix(dyn.context(q)), rtol=1e-10, atol=1e-12)
        assert np.all(np.diag(plant.CalcMassMatrix(ctx)) > np.diag(plant.CalcMassMatrix(bare)) + 0.9)


def discrete_loop(kp: float, kd: float, h: float, steps: int) -> float:
    """|e| after ``steps`` of symplectic Euler on e'' = -kp e - kd e' from e = 1 (what the
    discrete plant does with an actuation computed at each step's start)."""
    e, v = 1.0, 0.0
    for _ in range(steps):
        v += h * (-kp * e - kd * v)
        e += h * v
    return abs(e)


def test_the_step_resolves_the_loop(task):
    """The 6R's servo (1e6 N m/rad on about 1 kg m^2 of rotor): at the configured 1 ms the loop is
    at w h = 1 (marginal); the chosen step is a whole fraction of the structure's with w h and
    kd h within the margin; an explicit loop stiffer than the bound 4 / h^2 grows, one at the
    chosen step decays."""
    dyn = task.dyn
    plant = load_arm_plant(dyn.model_file, gravity=dyn.gravity)
    add_rotor_inertia(plant, dyn)
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, task.q_start)
    from weld_robot.flex.model import FlexModel
    kp, kd = servo_gains(plant.CalcMassMatrix(ctx), *FlexModel(dyn, task.structure).joint_servo())
    h = loop_step(kp, kd, 1e-3, 5e-4)
    assert np.sqrt(kp.max()) * h <= LOOP_MARGIN + 1e-12 and kd.max() * h <= LOOP_MARGIN + 1e-12
    assert 5e-4 / h == pytest.approx(round(5e-4 / h)) and h < 1e-3
    assert loop_step(np.array([100.0]), np.array([1.0]), 1e-3, 5e-4) == 1e-3      # a slow loop keeps the step
    j = int(np.argmax(kp))
    assert discrete_loop(kp[j], kd[j], h, 20000) < 1e-2
    assert discrete_loop(4.2 / 1e-6, 0.0, 1e-3, 200) > 1e3


def test_the_watch_names_the_divergence(task):
    dyn = task.dyn
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=1e-3)
    load_arm_plant(dyn.model_file, plant=plant, gravity=dyn.gravity)
    diagram = builder.Build()
    root = diagram.CreateDefaultContext()
    watch = DivergenceWatch(plant, np.full(dyn.n, 3.0), None)
    watch(root)                                                        # at rest: nothing
    v = np.zeros(dyn.n)
    v[4] = 90.0
    plant.SetVelocities(plant.GetMyMutableContextFromRoot(root), v)
    root.SetTime(0.734)
    with pytest.raises(DivergenceError, match=r"diverged at t = 0.7340 s .*joint 5 turns at 90 rad/s, 30 x its limit"):
        watch(root)
    x = plant.GetMyMutableContextFromRoot(root).get_mutable_discrete_state(0)
    x.SetAtIndex(dyn.n + 4, np.nan)                                 # the plant's own check refuses NaN
    with pytest.raises(DivergenceError, match="joint 5's state is not finite"):
        watch(root)


def test_the_reference_carries_the_tool():
    """A 1.2 kg tool with its TCP 2 cm out on the 6R: the reference's plant weighs what the fast
    model's arm does (the payload included), and its controller follows the TCP: from rest at
    q_start, 50 ms into a dual-S (the seam moved a few micrometres), the joints have not left
    q_start by more than 1e-4 rad (a controller that took the model's frame for the TCP would pull
    it 2 cm onto the seam)."""
    from pydrake.systems.analysis import Simulator
    from weld_robot.evaluation.plan import law_on, make_plan
    from weld_robot.evaluation.simulate import reference_diagram
    from weld_robot.scenario import with_overrides
    tool = {"mass": 1.2, "centre_of_mass": [0.0, 0.0, 0.03], "inertia": [0.004, 0.004, 0.001, 0.0, 0.0, 0.0],
            "tcp": [0.0, 0.0, 0.02, 0.0, 0.0, 0.0]}
    plan = make_plan(with_overrides(load_scenario(SIX_R), {"robot.tool": tool}))
    ld = reference_diagram(plan, law_on(plan, "double_s", 0.05, 0.1, 0.3))
    sim = Simulator(ld.diagram)
    root = sim.get_mutable_context()
    plant, q0 = ld.initial_positions
    plant.SetPositions(plant.GetMyMutableContextFromRoot(root), q0)
    sim.Initialize()
    sim.AdvanceTo(0.05)
    ctx = plant.GetMyContextFromRoot(root)
    arm = plan.dyn.arm.plant
    assert plant.CalcTotalMass(ctx) == pytest.approx(arm.CalcTotalMass(arm.CreateDefaultContext()), rel=1e-12)
    assert np.abs(plant.GetPositions(ctx) - q0).max() < 1e-4
