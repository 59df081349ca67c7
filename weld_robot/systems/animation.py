"""The Meshcat overlay of a weld replay: a LeafSystem drawing the beams (passive links included)
deformed by the motion-induced elastic displacement magnified K times, and the torch tip
(:mod:`weld_robot.studies.replay` builds the replay; :mod:`weld_robot.reports.animation` writes its HTML)."""
from __future__ import annotations


import numpy as np
from pydrake.geometry import Cylinder, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from weld_robot.flex.model import FlexModel

PASSIVE = ("left_crank", "pull_rod", "right_crank", "auxiliary_rod")


def _segment_pose(a: np.ndarray, b: np.ndarray) -> RigidTransform:
    """Pose of a z-axis cylinder from a to b."""
    d = b - a
    z = d / np.linalg.norm(d)
    x = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross([1.0, 0.0, 0.0], z)
    x /= np.linalg.norm(x)
    R = RotationMatrix(np.column_stack([x, np.cross(z, x), z]))
    return RigidTransform(R, 0.5 * (a + b))


class WeldOverlay(LeafSystem):
    """Draws the deformed beams (passive links included) and the magnified torch tip into
    Meshcat's recording, every 1/fps s.

    Input ports: q (n,) rad, elastic_coordinates y (r,), torch_vibration (6,).
    Args: meshcat; model: the KED model; basis: the Ritz vectors (N, r); magnify: K; fps.
    """

    def __init__(self, meshcat, model: FlexModel, basis: np.ndarray, magnify: float, fps: float) -> None:
        super().__init__()
        self.meshcat, self.model, self.basis, self.K = meshcat, model, basis, magnify
        self._q = self.DeclareVectorInputPort("q", model.dyn.n)
        self._y = self.DeclareVectorInputPort("elastic_coordinates", basis.shape[1])
        self._e = self.DeclareVectorInputPort("torch_vibration", 6)
        self.DeclarePeriodicPublishEvent(1.0 / fps, 0.0, self.Draw)
        pos0 = model.node_positions(np.zeros(model.dyn.n))
        for i, (link, a, b) in enumerate(model.elements):
            passive = link in PASSIVE
            colour = Rgba(0.2, 0.5, 0.9, 1) if passive else Rgba(0.95, 0.55, 0.1, 1)
            length = float(np.linalg.norm(pos0[b] - pos0[a]))
            meshcat.SetObject(f"/weld/beams/{i}_{link}", Cylinder(0.018 if passive else 0.03, length), colour)
        meshcat.SetObject("/weld/tip", Sphere(0.012), Rgba(0.9, 0.1, 0.1, 1))

    def Draw(self, context) -> None:
        t = context.get_time()
        q = self._q.Eval(context)
        U = self.basis @ self._y.Eval(context)
        pos = self.model.node_positions(q)
        idx = self.model.node_index
        for i, (link, a, b) in enumerate(self.model.elements):
            pa = pos[a] + self.K * U[idx[a]:idx[a] + 3]
            pb = pos[b] + self.K * U[idx[b]:idx[b] + 3]
            self.meshcat.SetTransform(f"/weld/beams/{i}_{link}", _segment_pose(pa, pb), t)
        tip = self.model.dyn.arm.pose(self.model.dyn.context(q)).translation() + self.K * self._e.Eval(context)[:3]
        self.meshcat.SetTransform("/weld/tip", RigidTransform(tip), t)
