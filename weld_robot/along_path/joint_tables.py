"""The path tables of a path in joint space (an air move): q(s), q'(s), q''(s) come from the path
itself, not from IK along a pose path; everything after that (the path-projected dynamics, the
reduced structure stepped along the path) is the same as along a seam
(:func:`weld_robot.along_path.tables.path_tables`), so every timing law and the fast diagram's
exact stepping apply to an air move unchanged."""
from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_limits

from weld_robot.along_path.rigid import path_dynamics
from weld_robot.along_path.stepping import flex_tables
from weld_robot.along_path.tables import PathTables
from weld_robot.flex.model import FlexModel
from weld_robot.robot.dynamics import RobotDynamics


def joint_path_tables(dyn: RobotDynamics, path, model: FlexModel | None = None, grid: int = 401,
                      flex_grid: int = 41, flex_step: float = 0.01, modes: int = 10,
                      stepped: int | None = None) -> PathTables:
    """Tabulate a joint-space ``path`` (``length`` and ``derivatives(s) -> q, q', q''``, e.g. a
    :class:`weld_robot.trajectory.joint_path.JointLine`) at ``grid`` points and, with ``model``,
    its structure (as :func:`weld_robot.along_path.tables.path_tables`).

    Raises:
        ValueError: a configuration on the path outside the joints' position limits.
    """
    s = np.linspace(0.0, path.length, grid)
    q, q1, q2 = path.derivatives(s)
    lo, hi = dyn.arm.q_lower, dyn.arm.q_upper
    bad = np.argwhere((q < lo - 1e-9) | (q > hi + 1e-9))
    if bad.size:
        k, j = bad[0]
        raise ValueError(f"the joint move passes joint {j + 1} = {q[k, j]:.4f} rad, outside its limits "
                         f"[{lo[j]:.4f}, {hi[j]:.4f}] rad")
    with threadpool_limits(limits=1, user_api="blas"):
        rigid = path_dynamics(dyn, s, q, q1, q2)
        flex = None if model is None else flex_tables(model, rigid, flex_grid, flex_step, modes, stepped=stepped)
    return PathTables(path, rigid, flex)
