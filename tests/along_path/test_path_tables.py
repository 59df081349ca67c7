"""The path tables: the rigid half against inverse dynamics, the flexible half against the full
132-DOF model along the path."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from weld_robot.along_path.grid import lerp
from weld_robot.along_path.rigid import rigid_tables
from weld_robot.trajectory.profiles import DoubleS


def frequencies_of_state_matrix(M: np.ndarray, K: np.ndarray, count: int) -> np.ndarray:
    """The first natural frequencies (Hz) of M x'' + K x = 0 from the eigenvalues of its
    first-order state matrix, by scipy's general (non-symmetric) eigensolver: a different route
    from the symmetric generalised eigenproblem the tables are built with."""
    from scipy.linalg import eig
    N = M.shape[0]
    A = np.block([[np.zeros((N, N)), np.eye(N)], [-np.linalg.solve(M, K), np.zeros((N, N))]])
    w = np.sort(np.abs(eig(A, right=False).imag))
    return w[1::2][:count] / (2 * np.pi)          # each frequency appears as +- i w


@pytest.fixture(scope="module")
def rigid(paper_task):
    return rigid_tables(paper_task.dyn, paper_task.path, paper_task.q_start)


@pytest.fixture(scope="module")
def tables(evaluator):
    return evaluator.tables


def test_q_of_s_follows_the_arc(dyn, rigid, paper_task):
    path = paper_task.path
    for s in np.linspace(0, path.length, 7):
        q = rigid.motion(s, 0.0, 0.0).q[0]
        np.testing.assert_allclose(dyn.arm.pose(dyn.context(q)).translation(), path.position(s), atol=1e-6)


def test_path_projected_torques_equal_inverse_dynamics(dyn, rigid, paper_task):
    """tau_m = a s'' + b s'^2 + d s' + g against RobotDynamics at the same (q, qdot, qddot), and
    the joint motion against the arc's twist and acceleration (J qdot = V, J qddot + Jdot qdot = A)."""
    path = paper_task.path
    law = DoubleS(0, path.length, 0.044, 0.037, 0.045)
    t = np.array([0.7, 2.0, 4.5, 6.3])
    s, sd, sdd, _ = law.evaluate(t)
    r = rigid.motion(s, sd, sdd)
    ref = dyn.drive_torques(r.q, r.v, r.a)
    np.testing.assert_allclose(r.motor_torque, ref.motor, atol=1e-6 * np.abs(ref.motor).max())
    np.testing.assert_allclose(r.motor_power, ref.power, atol=1e-6 * np.abs(ref.power).max() + 1e-12)
    _, _, V, A = path.evaluate(s, sd, sdd)
    for k in range(len(t)):
        ctx = dyn.context(r.q[k], r.v[k])
        J = dyn.arm.jacobian(ctx)
        np.testing.assert_allclose(J @ r.v[k], V[k], atol=1e-6 * np.abs(V[k]).max())
        np.testing.assert_allclose(J @ r.a[k] + dyn.arm.bias(ctx), A[k], atol=1e-5 * np.abs(A[k]).max())


def test_reduced_static_deflection_equals_the_full_models_along_the_path(tables):
    """Gravity deflection of the torch on the Ritz basis against the full model, at every grid
    point and halfway between (where the table interpolates): <= 1e-3 of its size."""
    ft = tables.flex
    s = np.r_[ft.s, 0.5 * (ft.s[1:] + ft.s[:-1])]
    full, red = ft.static_torch(s, reduced=False), ft.static_torch(s)
    scale = np.abs(full[:, :3]).max()
    assert np.abs(red[:, :3] - full[:, :3]).max() <= 1e-3 * scale
    assert scale > 1e-5        # a real sag (tens of micrometres)


def test_reduced_frequencies_equal_the_full_models(evaluator, tables):
    """At the path's start, middle and end the Ritz model's first five frequencies match the full
    model's to 0.1 % (the basis holds those modes at those points)."""
    ft, model = tables.flex, evaluator.flex_model
    V = ft.basis
    for k in (0, len(ft.s) // 2, len(ft.s) - 1):
        q = lerp(tables.rigid.s, tables.rigid.q, ft.s[k])[0]
        S = model.matrices(q)
        f_full = frequencies_of_state_matrix(S.M, S.K, 5)
        w2 = eigh(V.T @ S.K @ V, V.T @ S.M @ V, eigvals_only=True)[:5]
        np.testing.assert_allclose(np.sqrt(w2) / (2 * np.pi), f_full, rtol=1e-3)
        np.testing.assert_allclose(ft.frequencies_hz[k, :5], f_full, rtol=1e-6)   # two eigensolvers' rounding


def reduced_model(evaluator, tables, k):
    """M_r, C_r, K_r of the full model at grid point k, projected on the tables' basis."""
    q = lerp(tables.rigid.s, tables.rigid.q, tables.flex.s[k])[0]
    S = evaluator.flex_model.matrices(q)
    V = tables.flex.basis
    return V.T @ S.M @ V, V.T @ S.C @ V, V.T @ S.K @ V


def test_the_step_is_the_exact_solution_for_a_ramp_load(evaluator, tables):
    """The first-order-hold step at a grid point against an ODE solver on the continuous reduced
    model, for a load linear over the step, from a non-zero state: the stepped deviation from the
    quasi-static response plus that response is the solution y."""
    ft, k = tables.flex, 7
    r, h = ft.r, ft.step
    Mr, Cr, Kr = reduced_model(evaluator, tables, k)
    Minv = np.linalg.inv(Mr)
    rng = np.random.default_rng(3)
    z0, f0, f1 = rng.normal(size=2 * r) * 1e-6, rng.normal(size=r), rng.normal(size=r)

    def rhs(t, z):
        f = f0 + (f1 - f0) * t / h
        return np.r_[z[r:], Minv @ (f - Cr @ z[r:] - Kr @ z[:r])]

    sol = solve_ivp(rhs, (0, h), z0, method="DOP853", rtol=1e-12, atol=1e-18)
    static = lambda f: np.r_[np.linalg.solve(Kr, f), np.zeros(r)]
    np.testing.assert_allclose(ft.stiffness[k], Kr, rtol=1e-9, atol=1e-12 * np.abs(Kr).max())
    ys0, ys1 = np.linalg.solve(Kr, f0), np.linalg.solve(Kr, f1)
    e1 = ft.phi[k] @ (z0 - static(f0)) + ft.ramp[k] @ (ys0 - ys1)
    np.testing.assert_allclose(e1 + static(f1), sol.y[:, -1], rtol=1e-8, atol=1e-8 * np.abs(sol.y[:, -1]).max())


def test_quasi_static_table_is_where_a_held_load_settles(tables):
    """Under a load held constant the stepped structure, started away from it, settles to the
    quasi-static torch displacement the table predicts (Q [sddot, sdot^2, sdot] = T K_r^-1 f)."""
    ft, k = tables.flex, 11
    s, sd, sdd = ft.s[k:k + 1], np.array([0.7]), np.array([0.3])
    x = ft.initial_state(s, 0 * sd, 0 * sdd)                 # at rest, unloaded
    for _ in range(20000):                                   # 100 s: the slowest mode has decayed to < 1e-7
        x = ft.advance(x, s, sd, sdd)
    _, vib, quasi = ft.torch_parts(x, s, sd, sdd)
    predicted = ft.quasi_static[k] @ np.array([sdd[0], sd[0]**2, sd[0]])
    np.testing.assert_allclose(quasi[0], predicted, rtol=1e-12)
    np.testing.assert_allclose(vib[0], predicted, rtol=1e-6, atol=1e-7 * np.abs(predicted).max())


@pytest.mark.parametrize("stepped", [None, 16, 8])
def test_a_held_load_is_held_at_the_full_static_response_anywhere(tables, stepped):
    """Whatever is stepped (the rest condensed statically, Guyan) and wherever s is (between grid
    points too, for a long step whose stiff modes' Phi changes fast along s), a held load is held
    at its quasi-static response: no oscillation appears, the torch is where the tables of all
    coordinates say, T K_r^-1 f."""
    from weld_robot.along_path.stepping import tabulate
    full = tables.flex
    ft = tabulate(full.reduced, 0.04, stepped)
    assert ft.r == (full.r if stepped is None else stepped)
    s = np.array([0.37 * full.s[11] + 0.63 * full.s[12]])
    sd, sdd = np.array([0.04]), np.array([0.03])
    x = ft.initial_state(s, sd, sdd)
    for _ in range(250):                        # 10 s
        x = ft.advance(x, s, sd, sdd)
    total, vib, quasi = ft.torch_parts(x, s, sd, sdd)
    _, _, predicted = full.torch_parts(full.initial_state(s, sd, sdd), s, sd, sdd)
    np.testing.assert_allclose(quasi, predicted, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(vib, predicted, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(total - vib, full.static_torch(s), rtol=1e-9, atol=1e-15)


def test_cruising_leaves_only_the_physical_lag_whatever_the_step(tables):
    """Cruising at a constant speed through the grid, the oscillatory deviation (vibration minus
    quasi-static) that a 40 ms step leaves, stepping all coordinates or 16, and the optimiser's
    step (80 ms, 8 coordinates) leaves, is the 2.5 ms step's over the last 0.4 s: the physics (the
    lag behind a slowly changing quasi-static response, to a quarter of it: 6 % at 40 ms, 14 % at
    80 ms), not the interpolation of the step along s."""
    from conftest import QUICK as OPTIMISATION
    from weld_robot.along_path.stepping import tabulate
    full = tables.flex
    v = np.array([0.035])

    def cruise(ft):
        s = np.array([0.05])
        x = ft.initial_state(s, v, 0 * v)
        osc = []
        for _ in range(int(round(2.0 / ft.step))):
            s = s + v * ft.step
            x = ft.advance(x, s, v, 0 * v)
            _, vib, quasi = ft.torch_parts(x, s, v, 0 * v)
            osc.append(np.linalg.norm((vib - quasi)[0, :3]))
        return np.array(osc), np.linalg.norm(quasi[0, :3])

    fine, quasi = cruise(tabulate(full.reduced, 0.0025))
    lag = fine[-160:].mean()
    assert 1e-5 * quasi < lag < 1e-3 * quasi              # a lag, small beside the deflection
    for h, stepped in ((0.04, None), (0.04, 16), (OPTIMISATION.flex_step, OPTIMISATION.stepped)):
        coarse, _ = cruise(tabulate(full.reduced, h, stepped))
        assert abs(coarse[-int(round(0.4 / h)):].mean() - lag) <= 0.25 * lag, (h, stepped)


def test_the_exported_joint_motion_is_one_function_and_its_derivatives(tables):
    """joint_trajectory's qdot and qddot are the time derivatives of its q along a law (central
    differences, error O(d^2)), and q is the IK at the grid points."""
    from weld_robot.along_path.rigid import joint_trajectory
    rigid = tables.rigid
    law = DoubleS(0, rigid.s[-1], 0.04, 0.03, 0.03)
    t = np.random.default_rng(5).uniform(0.1, law.duration - 0.1, 40)
    d = 1e-4

    def at(tt):
        return joint_trajectory(rigid, *law.evaluate(tt)[:3])

    (q, qd, qdd), (qp, qdp, _), (qm, qdm, _) = at(t), at(t + d), at(t - d)
    np.testing.assert_allclose((qp - qm) / (2 * d), qd, rtol=0, atol=1e-7 * np.abs(qd).max())
    np.testing.assert_allclose((qdp - qdm) / (2 * d), qdd, rtol=0, atol=1e-5 * np.abs(qdd).max())
    q_grid, _, _ = joint_trajectory(rigid, rigid.s, 0 * rigid.s, 0 * rigid.s)
    np.testing.assert_allclose(q_grid, rigid.q, atol=1e-12)
