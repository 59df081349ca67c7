"""The pieces' maps (weld_robot.along_path.pieces): the kernels of A's change within a piece against
quadrature, and the per-length tables against the maps computed on their own."""
import numpy as np
import pytest

from oscillator import oscillator_tables
from weld_robot.along_path.pieces import pair_kernels


@pytest.mark.parametrize("tau", [1e-4, 1e-3, 0.08, 0.5])
def test_the_pair_kernels_against_quadrature(tau):
    """int_0^1 e^(x_i (1 - th) + x_j th) (th - 1/2)^r d th for modes from 30 to 1000 rad/s, a
    near-double pair (1e-3 apart) and one 0.3 rad/s apart, against composite Gauss-Legendre
    quadrature (256 intervals of 20 nodes), relative to the larger of the result and the two
    modes' e^x: 1e-14."""
    rng = np.random.default_rng(0)
    w = rng.uniform(30, 1000, 8)
    lam = -rng.uniform(0.01, 0.5, 8) * w + 1j * w
    lam = np.concatenate([lam, lam.conj()])
    lam[3], lam[5] = lam[2] + 1e-3, lam[4] + 0.3j
    x = lam * tau
    got = pair_kernels(x[None])[:, 0]
    u, wt = np.polynomial.legendre.leggauss(20)
    cuts = np.linspace(0, 1, 257)
    th = (0.5 * np.diff(cuts)[:, None] * (u + 1) + cuts[:-1, None]).ravel()
    wts = (0.5 * np.diff(cuts)[:, None] * wt).ravel()
    E = np.exp(x[:, None, None] * (1 - th) + x[None, :, None] * th)
    ex = np.abs(np.exp(x))
    for r in range(len(got)):
        ref = (E * (th - 0.5) ** r * wts).sum(-1)
        scale = np.maximum(np.abs(ref), np.maximum(ex[:, None], ex[None, :]))
        assert np.max(np.abs(got[r] - ref) / scale) < 1e-14


def test_the_tables_are_the_computed_pieces():
    """A piece of the common length from the tables (frozen maps and their change per unit
    offset and speed) is the same map as one computed on its own (:meth:`PieceMaps.compute`), at
    grid points along an oscillator stiffening along the path, to 1e-12."""
    ft = oscillator_tables(5.66, 0.02, 1e-3, 0.08, 0.2076, stiffening=0.4, points=17)
    P, tau = 7, 0.02
    Phi_c, Gam_c = ft.pieces.transition(tau, P)
    rng = np.random.default_rng(4)
    g = rng.integers(0, len(ft.lam), 6)
    rate = rng.normal(size=(6, 6, P))
    sigma = rng.normal(size=(6, Phi_c.shape[1] - 1)) * [1e-3, 0.3][:Phi_c.shape[1] - 1]
    weights = np.concatenate([np.ones((6, 1)), sigma], axis=1)
    Phi = np.einsum("mk,mkij->mij", weights, Phi_c[g])
    c = np.einsum("mk,mkij,mj->mi", weights, Gam_c[g], rate.reshape(6, -1))
    Phi_p, c_p = ft.pieces.compute(g, np.full(6, tau), rate, sigma)
    np.testing.assert_allclose(Phi, Phi_p, rtol=0, atol=1e-12 * np.abs(Phi_p).max())
    np.testing.assert_allclose(c, c_p, rtol=0, atol=1e-12 * np.abs(c_p).max())
