"""Closed-loop inverse kinematics of the synchronous controller (paper Sec 2.2, Eq 3-9), plain numpy.

Sign convention (docs/paper.md, item 4): e1 = pose_desired - pose_actual (rotation part as a rotation
vector), e2 = twist_desired - J qdot, with positive gains, so that the error obeys
de1/dt = -kp e1.  Eq 9:  qdot = J+ (V_d + kp e1),  qddot = J+ (A_d + kv e2 - Jdot qdot).
With kv = kp the commanded acceleration is the exact time derivative of the commanded velocity.
"""
from __future__ import annotations

import numpy as np


def damped_pinv(J: np.ndarray, threshold: float, max_damping: float) -> np.ndarray:
    """Pseudo-inverse (n, m) of J (m, n); damped least squares when the smallest singular value
    sigma drops below ``threshold``: lambda^2 = (1 - (sigma/threshold)^2) max_damping^2."""
    sigma_min = np.linalg.svd(J, compute_uv=False)[-1]
    lam2 = 0.0 if sigma_min >= threshold else (1 - (sigma_min / threshold) ** 2) * max_damping**2
    m = J.shape[0]
    return J.T @ np.linalg.inv(J @ J.T + lam2 * np.eye(m))


def clik_rates(J: np.ndarray, Jdot_qdot_fn, e1: np.ndarray, V_d: np.ndarray, A_d: np.ndarray,
               kp: float, kv: float, J_pinv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Commanded (qdot (n,), qddot (n,)) of Eq 9; ``Jdot_qdot_fn(qdot)`` returns Jdot qdot (6,)."""
    qdot = J_pinv @ (V_d + kp * e1)
    e2 = V_d - J @ qdot
    qddot = J_pinv @ (A_d + kv * e2 - Jdot_qdot_fn(qdot))
    return qdot, qddot
