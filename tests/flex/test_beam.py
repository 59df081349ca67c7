import numpy as np
import pytest
from scipy.linalg import eigh

from weld_robot.flex.beam import element_frame, element_matrices, transformation, tube_section, world_matrices

STEEL = dict(E=210e9, G=80e9, rho=7850.0)


def props(**kw):
    A, Iy, Iz, J = tube_section(0.08, 0.006)
    return dict(length=0.5, area=A, Iy=Iy, Iz=Iz * 1.7, J=J, **STEEL) | kw   # Iy != Iz on purpose


def test_element_properties():
    p = props()
    M, K = element_matrices(**p)
    np.testing.assert_allclose(M, M.T, atol=0); np.testing.assert_allclose(K, K.T, rtol=1e-12, atol=1e-6)
    assert np.linalg.eigvalsh(M).min() > 0
    w = np.linalg.eigvalsh(K)
    assert w.min() > -1e-6 * w.max()
    assert np.sum(w < 1e-9 * w.max()) == 6                # exactly six rigid-body modes
    # translational mass: a unit rigid translation carries rho A L
    for d in range(3):
        r = np.zeros(12); r[d] = r[6 + d] = 1.0
        assert r @ M @ r == pytest.approx(p["rho"] * p["area"] * p["length"], rel=1e-12)
    # rigid rotations are stress-free
    for axis in np.eye(3):
        u = np.zeros(12)
        u[3:6] = u[9:12] = axis
        u[6:9] = np.cross(axis, [p["length"], 0, 0])
        np.testing.assert_allclose(K @ u, 0, atol=1e-3)


def cantilever(n, L=2.0, axis=np.array([1.0, 0, 0]), ref=np.array([0, 1.0, 0])):
    p = props(length=L / n)
    Me, Ke = element_matrices(**p)
    lam = element_frame([0, 0, 0], axis, ref)
    Mw, Kw = world_matrices(Me, Ke, lam)
    N = 6 * (n + 1)
    M, K = np.zeros((N, N)), np.zeros((N, N))
    for e in range(n):
        s = slice(6 * e, 6 * e + 12)
        M[s, s] += Mw; K[s, s] += Kw
    return M[6:, 6:], K[6:, 6:], p


@pytest.mark.parametrize("n", [8, 12])
def test_cantilever_converges_to_euler_bernoulli(n):
    L = 2.0
    M, K, p = cantilever(n, L)
    f = np.sqrt(eigh(K, M, eigvals_only=True, subset_by_index=[0, 11])) / (2 * np.pi)
    m_per_L = p["rho"] * p["area"]
    found = list(f)
    for EI in (p["E"] * p["Iz"], p["E"] * p["Iy"]):              # both bending planes
        for bl in (1.8751, 4.6941, 7.8548):
            exact = bl**2 / (2 * np.pi) * np.sqrt(EI / (m_per_L * L**4))
            nearest = min(found, key=lambda x: abs(x - exact))
            assert nearest == pytest.approx(exact, rel=0.005)
    GJ, rhoIp = p["G"] * p["J"], p["rho"] * (p["Iy"] + p["Iz"])
    torsion = np.sqrt(GJ / rhoIp) / (4 * L)                        # (2k-1) pi/2L * c / 2 pi, k = 1
    axial = np.sqrt(p["E"] / p["rho"]) / (4 * L)
    f_all = np.sqrt(eigh(K, M, eigvals_only=True)) / (2 * np.pi)
    assert min(f_all, key=lambda x: abs(x - torsion)) == pytest.approx(torsion, rel=0.005)
    assert min(f_all, key=lambda x: abs(x - axial)) == pytest.approx(axial, rel=0.005)


def test_static_tip_deflection():
    L, P = 2.0, 1000.0
    M, K, p = cantilever(4, L)
    F = np.zeros(K.shape[0]); F[-6 + 1] = P            # tip force along world y (element y)
    u = np.linalg.solve(K, F)
    assert u[-6 + 1] == pytest.approx(P * L**3 / (3 * p["E"] * p["Iz"]), rel=1e-10)
    F = np.zeros(K.shape[0]); F[-6 + 2] = P
    assert np.linalg.solve(K, F)[-6 + 2] == pytest.approx(P * L**3 / (3 * p["E"] * p["Iy"]), rel=1e-10)


def test_rotating_the_structure_leaves_frequencies_unchanged(rng):
    M0, K0, _ = cantilever(6)
    f0 = eigh(K0, M0, eigvals_only=True)
    axis = rng.normal(size=3); axis /= np.linalg.norm(axis)
    ref = np.cross(axis, rng.normal(size=3))
    M1, K1, _ = cantilever(6, axis=axis, ref=ref)
    np.testing.assert_allclose(eigh(K1, M1, eigvals_only=True), f0, rtol=1e-9)


@pytest.mark.parametrize("field, value", [("area", 0.0), ("E", -1.0), ("length", np.nan), ("rho", 0.0)])
def test_bad_section_or_material_is_refused(field, value):
    with pytest.raises(ValueError, match=f"beam {field} = {value}"):
        element_matrices(**props(**{field: value}))


def test_transformation_is_orthogonal(rng):
    lam = element_frame([0, 0, 0], rng.normal(size=3), rng.normal(size=3))
    T = transformation(lam)
    np.testing.assert_allclose(T @ T.T, np.eye(12), atol=1e-12)
