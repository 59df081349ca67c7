"""The 12-DOF spatial Euler-Bernoulli beam element of paper Eq 24-32, plain numpy.

DOF order (element coordinates, Eq 24): node A u1-u3 translations, u4-u6 rotations; node B u7-u12.
Shape functions: linear for axial and torsion, cubic Hermite for bending (Eq 25).  Mass: consistent,
with the section's mass on the axis and the torsional inertia rho * I_p, I_p = I_y + I_z (Eq 26; the
rotary inertia of bending is neglected as in the paper).  Stiffness (Eq 28): EA, E I_z (bending in
the x-y plane), E I_y (x-z plane) and G J.
"""
from __future__ import annotations

import numpy as np


def _check(**values: float) -> None:
    for name, v in values.items():
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"beam {name} = {v} must be finite and > 0")


def element_matrices(*, length: float, area: float, Iy: float, Iz: float, J: float, E: float,
                     G: float, rho: float) -> tuple[np.ndarray, np.ndarray]:
    """Consistent mass and stiffness (12, 12) in element coordinates, SI units.

    Args (keyword only): length m; area m^2; Iy, Iz second moments about the element's y and z
    axes, m^4; J torsion constant, m^4; E, G moduli, Pa; rho density, kg/m^3.
    Raises:
        ValueError: a non-positive or non-finite value, naming it.
    """
    _check(length=length, area=area, Iy=Iy, Iz=Iz, J=J, E=E, G=G, rho=rho)
    L = length
    M = np.zeros((12, 12))
    K = np.zeros((12, 12))
    m = rho * area * L
    # axial (u1, u7) and torsion (u4, u10)
    lin = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    for idx, mass, stiff in (([0, 6], m, E * area / L), ([3, 9], rho * (Iy + Iz) * L, G * J / L)):
        M[np.ix_(idx, idx)] += mass * lin
        K[np.ix_(idx, idx)] += stiff * np.array([[1.0, -1.0], [-1.0, 1.0]])
    # bending: Hermite cubic on (w_A, theta_A, w_B, theta_B)
    mb = m / 420.0 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                               [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
    kb = np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                   [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]]) / L**3
    # x-y plane: v = u2, theta_z = u6 (theta_z = +dv/dx); x-z plane: w = u3, theta_y = u5 (= -dw/dx)
    for idx, EI, sign in (([1, 5, 7, 11], E * Iz, 1.0), ([2, 4, 8, 10], E * Iy, -1.0)):
        S = np.diag([1.0, sign, 1.0, sign])
        M[np.ix_(idx, idx)] += S @ mb @ S
        K[np.ix_(idx, idx)] += EI * (S @ kb @ S)
    return M, K


def element_frame(a: np.ndarray, b: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Rotation (3, 3) whose rows are the element axes x (A to B), y, z in world coordinates;
    y is ``reference`` made normal to x (another axis is used if they are parallel)."""
    x = np.asarray(b, float) - np.asarray(a, float)
    L = np.linalg.norm(x)
    if L <= 0:
        raise ValueError(f"beam element has zero length between {a} and {b}")
    x /= L
    for ref in (np.asarray(reference, float), np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])):
        y = ref - (ref @ x) * x
        if np.linalg.norm(y) > 1e-6:
            y /= np.linalg.norm(y)
            return np.vstack([x, y, np.cross(x, y)])
    raise ValueError("no reference axis normal to the element")  # pragma: no cover


def transformation(lam: np.ndarray) -> np.ndarray:
    """T (12, 12) = blockdiag(lam, lam, lam, lam): u_element = T u_world (Eq 31)."""
    T = np.zeros((12, 12))
    for k in range(4):
        T[3 * k:3 * k + 3, 3 * k:3 * k + 3] = lam
    return T


def world_matrices(M: np.ndarray, K: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Element matrices in world coordinates: T^T M T, T^T K T (Eq 32)."""
    T = transformation(lam)
    return T.T @ M @ T, T.T @ K @ T


def tube_section(outer_diameter: float, wall: float) -> tuple[float, float, float, float]:
    """(area, Iy, Iz, J) of a circular tube, m^2 and m^4 (J = I_p = Iy + Iz for a circle)."""
    _check(outer_diameter=outer_diameter, wall=wall)
    ro = outer_diameter / 2
    if wall > ro:
        raise ValueError(f"beam wall = {wall} exceeds the outer radius {ro}")
    ri = ro - wall
    A = np.pi * (ro**2 - ri**2)
    I = np.pi / 4 * (ro**4 - ri**4)
    return A, I, I, 2 * I
