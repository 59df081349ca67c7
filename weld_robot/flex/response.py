"""Elastic response of the structure along a rigid trajectory (paper Eq 40, Newmark-beta).

The step: the structure's modes that matter are the first few (7-30 Hz at the paper's pose; the
first ten stay below ~45 Hz along the weld path).  Average-acceleration Newmark has no amplitude
error and a period error of (w h)^2 / 12: h = 1 ms keeps it below 0.3 % up to 30 Hz and below 1 %
up to 50 Hz (>= 20 steps per period), the reference diagram's 0.5 ms below 0.3 % up to 60 Hz.
Higher modes respond quasi-statically to the slow welding motion.  The instantaneous structure
(assumption 2) is re-assembled at every step.

Everything here is a plain function of its arguments: :func:`elastic_start` and
:func:`elastic_step` are what the reference diagram's FlexibleStructure calls.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from weld_robot.flex.model import FlexModel, StructureMatrices
from weld_robot.flex.newmark import Newmark

DEFAULT_DT = 1e-3        # s


@dc.dataclass(frozen=True)
class ElasticSample:
    """The structure at one instant: state and what the torch sees."""
    u: np.ndarray              # (N,) elastic coordinates
    v: np.ndarray              # (N,) their rates
    a: np.ndarray              # (N,) their accelerations
    torch_total: np.ndarray    # (6,) torch elastic [translation m; rotation rad]
    torch_vibration: np.ndarray     # (6,) its motion-induced part: total - static gravity deflection
    torch_quasi_static: np.ndarray  # (6,) the static response to the motion's inertial load


def _torch_parts(S: StructureMatrices, gravity_load: np.ndarray, u: np.ndarray):
    """(total, motion-induced, quasi-static motion-induced) torch displacement of state u."""
    lu = lu_factor(S.K)
    u_g = lu_solve(lu, gravity_load)
    u_qs = lu_solve(lu, S.load) - u_g
    T = S.torch_map
    return T @ u, T @ (u - u_g), T @ u_qs


def elastic_start(model: FlexModel, q, v, a) -> ElasticSample:
    """At rest in static equilibrium under the load of the rigid motion (q, v, a)."""
    S = model.matrices(q, v, a)
    u = np.linalg.solve(S.K, S.load)
    zero = np.zeros_like(u)
    return ElasticSample(u, zero, zero, *_torch_parts(S, S.M @ model.gravity_field(), u))


def elastic_step(model: FlexModel, newmark: Newmark | None, x: ElasticSample, q, v, a) -> ElasticSample:
    """One Newmark step from ``x`` to the rigid motion (q, v, a) at the end of the step, with
    the structure assembled there (``newmark`` None: no step, the state ``x`` seen at (q, v, a))."""
    S = model.matrices(q, v, a)
    if newmark is None:
        u1, v1, a1 = x.u, x.v, x.a
    else:
        u1, v1, a1 = newmark.step(S.M, S.C, S.K, x.u, x.v, x.a, S.load)
    return ElasticSample(u1, v1, a1, *_torch_parts(S, S.M @ model.gravity_field(), u1))


def elastic_response(model: FlexModel, q: np.ndarray, v: np.ndarray, vdot: np.ndarray,
                     dt: float = DEFAULT_DT) -> dict[str, np.ndarray]:
    """Torch elastic displacement along a rigid trajectory sampled every ``dt`` s.

    Args:
        q, v, vdot: (steps, n) joint angles, rates, accelerations at t_k = k dt.
    Returns:
        ``t`` (steps,), ``torch`` (steps, 6) [m, m, m, rad, rad, rad], ``u`` (steps, N) elastic state.
    """
    nm = Newmark(dt)
    x = elastic_start(model, q[0], v[0], vdot[0])
    torch = np.empty((len(q), 6))
    U = np.empty((len(q), model.N))
    torch[0], U[0] = x.torch_total, x.u
    for k in range(1, len(q)):
        x = elastic_step(model, nm, x, q[k], v[k], vdot[k])
        torch[k], U[k] = x.torch_total, x.u
    return {"t": dt * np.arange(len(q)), "torch": torch, "u": U}
