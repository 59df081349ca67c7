"""Elastic response of the structure along a rigid trajectory (paper Eq 40, Newmark-beta).

The step: the structure's modes that matter are the first few (7-30 Hz at the paper's pose; the
first ten stay below ~45 Hz along the weld path).  Average-acceleration Newmark has no amplitude
error and a period error of (w h)^2 / 12: h = 1 ms keeps it below 0.3 % up to 50 Hz, i.e. >= 20
steps per period of every mode below 50 Hz.  Higher modes respond quasi-statically to the slow
welding motion.  The instantaneous structure (assumption 2) is re-assembled every
``reassemble_every`` steps, by default every step: each re-assembly switches the stiffness under
the gravity sag, and doing it only every 10 ms kicked the structure enough to raise Ob3 by ~5 %
for scheme B (measured against re-assembly every step).
"""
from __future__ import annotations

import numpy as np

from weld_robot.flex.model import FlexModel
from weld_robot.flex.newmark import NewmarkStepper

DEFAULT_DT = 1e-3        # s
DEFAULT_REASSEMBLE = 1   # steps


class ElasticIntegrator:
    """Newmark integration of the KED model driven by a rigid motion (q, v, vdot) sample by sample.

    ``start`` puts the structure at rest in static equilibrium under the first sample's load, so
    that gravity does not ring the structure at t = 0; each ``step`` advances by ``dt`` to the next
    sample (its load), re-assembling the matrices every ``reassemble_every`` steps.
    """

    def __init__(self, model: FlexModel, dt: float = DEFAULT_DT,
                 reassemble_every: int = DEFAULT_REASSEMBLE) -> None:
        if reassemble_every < 1:
            raise ValueError(f"reassemble_every = {reassemble_every} must be >= 1")
        self.model, self.dt, self.reassemble_every = model, dt, int(reassemble_every)
        self.stepper = NewmarkStepper(dt)
        self.k = 0
        self._S = None

    def _assemble(self, q, v, a) -> None:
        self._S = self.model.matrices(q, v, a)
        self.stepper.set_matrices(self._S.M, self._S.C, self._S.K)

    def _load(self, q, v, a) -> np.ndarray:
        S = self._S
        return S.M @ (self.model.gravity_field() - self.model.rigid_accelerations(q, v, a))

    def start(self, q, v, a) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        self.k = 0
        self._assemble(q, v, a)
        u = np.linalg.solve(self._S.K, self._S.load)
        zero = np.zeros_like(u)
        return u, zero, zero

    def step(self, state, q, v, a):
        """Advance (u, u', u'') one step to the sample (q, v, a); returns the new state."""
        self.k += 1
        if self.k % self.reassemble_every == 0:
            self._assemble(q, v, a)
        return self.stepper.step(*state, self._load(q, v, a))

    def torch(self, u: np.ndarray) -> np.ndarray:
        """Torch-tip elastic displacement [translation m; rotation rad] (6,) of the state u, with
        the torch map of the last assembly."""
        return self._S.torch_map @ u


def elastic_response(model: FlexModel, q: np.ndarray, v: np.ndarray, vdot: np.ndarray,
                     dt: float = DEFAULT_DT, reassemble_every: int = DEFAULT_REASSEMBLE
                     ) -> dict[str, np.ndarray]:
    """Torch elastic displacement along a rigid trajectory sampled every ``dt`` s.

    Args:
        q, v, vdot: (steps, n) joint angles, rates, accelerations at t_k = k dt.
    Returns:
        ``t`` (steps,), ``torch`` (steps, 6) [m, m, m, rad, rad, rad], ``u`` (steps, N) elastic state.
    """
    integ = ElasticIntegrator(model, dt, reassemble_every)
    state = integ.start(q[0], v[0], vdot[0])
    torch = np.empty((len(q), 6))
    U = np.empty((len(q), model.N))
    torch[0], U[0] = integ.torch(state[0]), state[0]
    for k in range(1, len(q)):
        state = integ.step(state, q[k], v[k], vdot[k])
        torch[k], U[k] = integ.torch(state[0]), state[0]
    return {"t": dt * np.arange(len(q)), "torch": torch, "u": U}
