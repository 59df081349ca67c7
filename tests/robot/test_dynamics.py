import numpy as np
import pytest

from conftest import ROOT, random_configuration
from weld_robot.robot.dynamics import RobotDynamics


def independent_energy(dyn, q, v, h=1e-6):
    """Kinetic energy with the passive links' velocities from finite differences of their poses."""
    par = dyn.parallelogram
    ctx = dyn.context(q, v)
    e = dyn.kinetic_energy(ctx) - par.kinetic_energy(ctx)
    poses = []
    for s in (1, -1):
        m = par.motions(dyn.context(q + s * h * v))
        poses.append({b.name: (m[b.name].p + m[b.name].R @ b.inertia.com, m[b.name].R) for b in par.bodies})
    m0 = par.motions(dyn.context(q))
    for b in par.bodies:
        (c1, R1), (c2, R2) = poses[0][b.name], poses[1][b.name]
        vc = (c1 - c2) / (2 * h)
        Wm = (R1 - R2) / (2 * h) @ m0[b.name].R.T
        w = np.array([Wm[2, 1], Wm[0, 2], Wm[1, 0]])
        I_W = m0[b.name].R @ b.inertia.inertia @ m0[b.name].R.T
        e += 0.5 * b.inertia.mass * vc @ vc + 0.5 * w @ I_W @ w
    return e


def test_energy_balance_without_gravity_and_damping(dyn):
    """sum(tau . qdot) = dE/dt along a smooth motion; E includes rotors and passive links."""
    q0 = np.radians([10, 70, -10, 20, -40, 30])
    A = np.array([0.4, 0.3, 0.3, 0.5, 0.4, 0.6])
    w = np.array([1.1, 0.7, 1.3, 0.9, 1.7, 0.5])
    traj = lambda t: (q0 + A * np.sin(w * t), A * w * np.cos(w * t), -A * w**2 * np.sin(w * t))
    dt = 1e-4
    for t in (0.3, 1.1, 2.0):
        q, v, a = traj(t)
        power = dyn.joint_torques(dyn.context(q, v), a, gravity=False, damping=False) @ v
        e_p = independent_energy(dyn, *traj(t + dt)[:2])
        e_m = independent_energy(dyn, *traj(t - dt)[:2])
        assert power == pytest.approx((e_p - e_m) / (2 * dt), rel=1e-5, abs=1e-8)


def test_static_gravity_by_hand(params, dyn):
    """Rear arm vertical, everything distal horizontal: moments of the weights about the pins."""
    L, g, grav = params.links, params.geometry, params.gravity
    q = np.radians([0, 90, 0, 0, 0, 0])
    tau = dyn.joint_torques(dyn.context(q), np.zeros(6))
    front, rear = L.rotating_arm_front, L.rotating_arm_rear
    x0 = front.length
    moment = (front.mass * front.com - rear.mass * rear.com
              + L.forearm.mass * (x0 + L.forearm.com)
              + L.wrist.mass * (x0 + L.forearm.length + L.wrist.com)
              + g.torch_mass * (x0 + L.forearm.length + L.wrist.length + g.torch_length / 2))
    # left crank points back along the rotating arm's rear part; the pull rod hangs at its tip
    passive = -L.left_crank.mass * L.left_crank.com - L.pull_rod.mass * L.left_crank.length
    expected = grav * (moment + passive)
    # models/weld_robot.sdf stores 12 significant digits
    assert tau[2] == pytest.approx(expected, rel=1e-10)
    assert tau[1] == pytest.approx(expected, rel=1e-10)  # same lever arms about the shoulder
    wrist = grav * (L.wrist.mass * L.wrist.com + g.torch_mass * (L.wrist.length + g.torch_length / 2))
    assert tau[4] == pytest.approx(wrist, rel=1e-10)
    np.testing.assert_allclose(tau[[0, 3, 5]], 0, atol=1e-12)
    t = dyn.drive_torques(q, np.zeros(6), np.zeros(6))
    assert t.link[1] == pytest.approx(0, abs=1e-10)          # drive 2 carries no weight here
    assert t.motor[2] == pytest.approx(expected / params.drives[2].gear_ratio, rel=1e-10)


def test_passive_links_gravity_by_virtual_work(dyn, rng):
    """Passive-link gravity torques equal -dV/dq, V from their centre-of-mass heights."""
    par, grav, h = dyn.parallelogram, dyn.params.gravity, 1e-6
    masses = {b.name: b.inertia.mass for b in par.bodies}

    def V(q):
        m = par.motions(dyn.context(q))
        return sum(masses[b.name] * grav * (m[b.name].p + m[b.name].R @ b.inertia.com)[2] for b in par.bodies)

    for _ in range(5):
        q = random_configuration(rng, dyn)
        tau = par.torques(dyn.context(q), np.zeros(6), gravity=True)
        grad = np.array([(V(q + h * e) - V(q - h * e)) / (2 * h) for e in np.eye(6)])
        np.testing.assert_allclose(tau, grad, atol=1e-6)


def test_motor_power_sums_to_joint_power_and_damping_dissipates(dyn, rng):
    q = random_configuration(rng, dyn)
    v, a = rng.normal(size=6) * 0.3, rng.normal(size=6)
    t = dyn.drive_torques(q, v, a)
    assert t.power.sum() == pytest.approx(t.joint @ v, rel=1e-12)
    ctx = dyn.context(q, v)
    diss = (dyn.joint_torques(ctx, a) - dyn.joint_torques(ctx, a, damping=False)) @ v
    expected = sum(d.motor_damping * (d.gear_ratio * w) ** 2
                   for d, w in zip(dyn.params.drives, dyn.G @ v))
    assert diss == pytest.approx(expected, rel=1e-12)


def test_drive_torques_vectorised(dyn, rng):
    q = np.array([random_configuration(rng, dyn) for _ in range(4)])
    v, a = rng.normal(size=(4, 6)), rng.normal(size=(4, 6))
    t = dyn.drive_torques(q, v, a)
    assert t.motor.shape == (4, 6)
    np.testing.assert_allclose(t.motor[2], dyn.drive_torques(q[2], v[2], a[2]).motor)


def test_mass_matrix_is_the_kinetic_energy_hessian(dyn, rng):
    """0.5 v^T M(q) v equals the body-by-body kinetic energy, for any v (so M is complete)."""
    for _ in range(3):
        q = random_configuration(rng, dyn)
        v = rng.normal(size=6)
        M = dyn.mass_matrix(dyn.context(q, v))
        assert 0.5 * v @ M @ v == pytest.approx(dyn.kinetic_energy(dyn.context(q, v)), rel=1e-12)
        np.testing.assert_allclose(M, M.T, atol=1e-12 * np.abs(M).max())


def test_a_generic_arm_gets_the_drives_the_plant_lacks(tmp_path):
    """A URDF without rotor data: the whole G^T D G comes from the drives given."""
    from weld_robot.robot.dynamics import Drives
    urdf = ROOT / "tests" / "data" / "six_r_arm.urdf"
    drives = Drives(gear_ratio=np.full(6, 100.0), rotor_inertia=np.full(6, 1e-4),
                    motor_damping=np.zeros(6), G=np.eye(6))
    arm_dyn = RobotDynamics(urdf, "tool0", 9.81, drives)
    q = np.zeros(6)
    bare = arm_dyn.plant.CalcMassMatrix(arm_dyn.context(q))
    np.testing.assert_allclose(arm_dyn.mass_matrix(arm_dyn.context(q)) - bare, np.eye(6) * 1e-4 * 100**2,
                               atol=1e-12)
