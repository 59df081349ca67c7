"""The paper's schemes on a front (Sec 5.2): A the least time, B the least vibration, C the least
energy, among the feasible points."""
from __future__ import annotations

import numpy as np


def pick_schemes(res: dict) -> dict[str, int]:
    """Indices of schemes A, B and C among the rows of ``res["F"]`` (m, 3) whose ``res["G"]``
    are all <= 0; RuntimeError when none is feasible."""
    feas = np.flatnonzero(np.all(res["G"] <= 0, axis=1))
    if feas.size == 0:
        raise RuntimeError("no feasible candidate on the front")
    F = res["F"][feas]
    return {"A": int(feas[np.argmin(F[:, 0])]), "B": int(feas[np.argmin(F[:, 2])]),
            "C": int(feas[np.argmin(F[:, 1])])}
