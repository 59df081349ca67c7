"""The path tables: the rigid half against inverse dynamics, the flexible half against the full
132-DOF model along the path."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from weld_robot.along_path.grid import lerp
from weld_robot.along_path.rigid import rigid_tables
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.profile import PiecewiseProfile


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
def tables(paper_plan):
    return paper_plan.tables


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


def test_reduced_frequencies_equal_the_full_models(paper_plan, tables):
    """At the path's start, middle and end the Ritz model's first five frequencies match the full
    model's to 0.1 % (the basis holds those modes at those points)."""
    ft, model = tables.flex, paper_plan.flex_model
    V = ft.reduced.basis
    for k in (0, len(ft.s) // 2, len(ft.s) - 1):
        q = lerp(tables.rigid.s, tables.rigid.q, ft.s[k])[0]
        S = model.matrices(q)
        f_full = frequencies_of_state_matrix(S.M, S.K, 5)
        w2 = eigh(V.T @ S.K @ V, V.T @ S.M @ V, eigvals_only=True)[:5]
        np.testing.assert_allclose(np.sqrt(w2) / (2 * np.pi), f_full, rtol=1e-3)
        np.testing.assert_allclose(ft.frequencies_hz[k, :5], f_full, rtol=1e-6)   # two eigensolvers' rounding


def reduced_model(paper_plan, tables, k):
    """M_r, C_r, K_r of the full model at grid point k, projected on the tables' basis."""
    q = lerp(tables.rigid.s, tables.rigid.q, tables.flex.s[k])[0]
    S = paper_plan.flex_model.matrices(q)
    V = tables.flex.reduced.basis
    return V.T @ S.M @ V, V.T @ S.C @ V, V.T @ S.K @ V


class Cubic(PiecewiseProfile):
    """s(t) = s0 + v0 t + c t^3 on [0, T]: a piece of path motion with a polynomial input."""

    def __init__(self, s0: float, v0: float, c: float, T: float) -> None:
        self.q0, self.v0 = s0, v0
        self.q1, self.v1 = s0 + v0 * T + c * T**3, v0 + 3 * c * T * T
        self.breaks, self.coeffs = np.array([0.0, T]), np.array([[s0, v0, 0.0, c]])


def test_a_piece_is_the_solution_of_the_reduced_model_varying_along_the_path(paper_plan, tables):
    """One 80 ms piece at a dynamics grid point (the motion stays nearest to it), from a non-zero
    state, with an input polynomial in time: y and y' at its end are an ODE solver's on the
    reduced model's own M, C, K and loads there (assembled again from the full model), M^-1 K and
    M^-1 C varying linearly along the path (their central differences on the fine grid), the
    load's static response following the path within the piece, K (S + S' (s - s_f)) u.  The
    piece takes the variation to first order, with the position linear in time about the piece's
    middle (this law's s(t) has a cubic term, 16 % of its motion over the piece): the variation
    changes y and y' by more than 1e-5 of their size over these 0.02 mm, and the piece agrees
    with the varying model at least 20 times closer than that."""
    ft = tables.flex
    k = 7                                   # a grid point of the tables, also one of the dynamics'
    g = int(np.argmin(np.abs(ft.dynamics_s - ft.s[k])))
    assert ft.dynamics_s[g] == pytest.approx(ft.s[k], abs=1e-12)
    law = Cubic(ft.s[k], 2e-4, 5e-3, 0.08)                       # moves 0.02 mm: stays nearest g
    m, h = ft.r, 0.08
    rng = np.random.default_rng(3)
    y0, v0 = rng.normal(size=m) * 1e-6, rng.normal(size=m) * 1e-5
    u = lambda t: np.array([6 * 5e-3 * t, (2e-4 + 3 * 5e-3 * t * t) ** 2, 2e-4 + 3 * 5e-3 * t * t])
    Mk, Kk = ft.dynamics_mass[g], ft.dynamics_stiffness[g]
    # C from the state matrix's modal data (A = W diag(lambda) W^-1: its lower right block is -M^-1 C)
    A = [((ft.W[j] * ft.lam[j]) @ ft.Winv[j]).real for j in (g - 1, g, g + 1)]
    Minv_C, Minv_K = -A[1][m:, m:], -A[1][m:, :m]
    np.testing.assert_allclose(Minv_K, np.linalg.solve(Mk, Kk), rtol=1e-8, atol=1e-10 * np.abs(Minv_K).max())
    ds = ft.dynamics_s[g + 1] - ft.dynamics_s[g - 1]
    dC, dK = (-(A[2][m:, m:] - A[0][m:, m:]) / ds, -(A[2][m:, :m] - A[0][m:, :m]) / ds)
    slope = (ft.dynamics_static[g + 1] - ft.dynamics_static[g - 1]) / ds
    s_of = lambda t: ft.s[k] + 2e-4 * t + 5e-3 * t ** 3

    def rhs(t, z, varying=True):
        sigma = s_of(t) - ft.dynamics_s[g]
        ys = u(t) @ ft.dynamics_static[g] + sigma * (u(t) @ slope)       # the static response there
        GK, GC = (Minv_K + sigma * dK, Minv_C + sigma * dC) if varying else (Minv_K, Minv_C)
        return np.r_[z[m:], -GK @ (z[:m] - ys) - GC @ z[m:]]

    def solve(varying):
        return solve_ivp(rhs, (0, h), np.r_[y0, v0], method="DOP853", rtol=1e-12, atol=1e-20, args=(varying,)).y[:, -1]
    sol, frozen = solve(True), solve(False)
    batch = LawBatch([law])
    ys0 = u(0.0) @ ft.dynamics_static[g]
    state = np.r_[y0 - ys0, v0, ys0][None]
    new, y, _ = ft.advance(state, 0.0, h, batch)
    rel = lambda a, b: np.abs(a - b).max() / np.abs(b).max()
    effect_y, effect_v = rel(frozen[:m], sol[:m]), rel(frozen[m:], sol[m:])
    assert effect_y > 1e-5 and effect_v > 1e-5                         # the variation matters here
    assert rel(y[0, -1], sol[:m]) < effect_y / 20 and rel(new[0, m:2 * m], sol[m:]) < effect_v / 20


@pytest.mark.parametrize("stepped", [None, 8, 4])
def test_the_condensed_structure_keeps_the_full_static_response(tables, stepped):
    """Whatever is stepped (the rest condensed statically, Guyan, with the condensed coordinates'
    own static share added back), a structure at rest in its static equilibrium under a path state
    shows the torch the whole reduced model's static response T K^-1 f u, solved here from the
    reduced matrices at every grid point."""
    from weld_robot.along_path.stepping import tabulate
    red = tables.flex.reduced
    ft = tabulate(red, 0.08, stepped)
    rng = np.random.default_rng(11)
    u = rng.normal(size=(len(ft.s), 3)) * [0.5, 0.01, 0.1]                   # sddot, sdot^2, sdot
    u[:, 1] = np.abs(u[:, 1])
    sd = np.sqrt(u[:, 1])
    u[:, 2] = sd
    y = np.einsum("kj,kjm->km", u, ft.static)                             # at rest: y = S u
    _, vib, quasi = ft.torch_array(y, ft.s, sd, u[:, 0]).transpose(1, 0, 2)
    # the load on the reduced coordinates per unit u, as tabulate forms it (inertial minus the
    # static sag's own motion), then the full reduced model's static torch response
    xs = np.linalg.solve(red.K, red.gravity[..., None])[..., 0]
    dxs = np.gradient(xs, red.s, axis=0)
    ddxs = np.gradient(dxs, red.s, axis=0)
    f = (red.inertial[:, 0] - np.einsum("kij,kj->ki", red.M, dxs)) * u[:, :1] \
        + (red.inertial[:, 1] - np.einsum("kij,kj->ki", red.M, ddxs)) * u[:, 1:2] \
        - np.einsum("kij,kj->ki", red.C, dxs) * u[:, 2:]
    expected = np.einsum("kir,kr->ki", red.torch, np.linalg.solve(red.K, f[..., None])[..., 0])
    scale = np.abs(expected).max()
    np.testing.assert_allclose(vib, expected, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(quasi, expected, rtol=0, atol=1e-8 * scale)


def test_cruising_leaves_only_the_physical_lag_whatever_the_piece(tables):
    """Cruising at a constant speed through the grid, the oscillatory deviation (vibration minus
    quasi-static) is a lag behind the slowly changing quasi-static response, under 1 % of it,
    and pieces of 80 ms (each crossing a few of the frozen systems' grid points) add to it under
    0.2 % of the deflection over the last 0.4 s against pieces of 2.5 ms."""
    ft = tables.flex
    v = 0.035
    law = Cubic(0.05, v, 0.0, 2.2)
    batch = LawBatch([law])

    def cruise(piece: float) -> tuple[np.ndarray, float]:
        x = ft.initial_state(np.array([0.05]), np.array([v]), np.array([0.0]))
        osc, t = [], 0.0
        for _ in range(int(round(2.0 / piece))):
            x, y, _ = ft.advance(x, t, t + piece, batch)
            t += piece
            s = np.array([0.05 + v * t])
            total, vib, quasi = (p[0] for p in ft.torch_array(y[:, 0], s, np.array([v]), np.array([0.0])).transpose(1, 0, 2))
            osc.append(np.linalg.norm((vib - quasi)[:3]))
        return np.array(osc), float(np.linalg.norm(quasi[:3]))

    fine, quasi = cruise(0.0025)
    lag = fine[-160:].mean()
    assert 0 < lag < 1e-2 * quasi                         # a lag, small beside the deflection
    coarse, _ = cruise(0.08)
    assert np.abs(coarse[-5:] - fine[31::32][-5:]).max() < 2e-3 * quasi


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
