"""Everything that depends on the configuration alone, tabulated once along the weld path: the
rigid robot (:mod:`.rigid`) and, when a structure is given, the reduced structure stepped for a
batch of candidates (:mod:`.reduced`, :mod:`.stepping`)."""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from threadpoolctl import threadpool_limits

from weld_robot.along_path.rigid import RigidTables, rigid_tables
from weld_robot.along_path.stepping import FlexTables, flex_tables
from weld_robot.flex.model import FlexModel
from weld_robot.robot.dynamics import RobotDynamics


@dc.dataclass(frozen=True)
class PathTables:
    """The rigid tables, and the structure's when it was tabulated, along ``path``."""
    path: object
    rigid: RigidTables
    flex: FlexTables | None

    @property
    def length(self) -> float:
        return float(self.rigid.s[-1])


def path_tables(dyn: RobotDynamics, path, q_start: np.ndarray, model: FlexModel | None = None,
                grid: int = 401, flex_grid: int = 41, flex_step: float = 0.01,
                modes: int = 10, stepped: int | None = None) -> PathTables:
    """Tabulate ``path`` for the robot ``dyn`` and, when ``model`` is given, its structure.

    BLAS runs single-threaded here: the structure's 132 x 132 solves and eigenproblems are slower
    with OpenBLAS's threads on a shared 2-core machine (benchmarks/README.md)."""
    with threadpool_limits(limits=1, user_api="blas"):
        rigid = rigid_tables(dyn, path, q_start, grid)
        flex = None if model is None else flex_tables(model, rigid, flex_grid, flex_step, modes, stepped=stepped)
    return PathTables(path, rigid, flex)
