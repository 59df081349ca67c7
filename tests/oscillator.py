"""A single mode as the reduced structure along the path: the stepping tests' structure."""
import numpy as np

from weld_robot.along_path.reduced import ReducedPath
from weld_robot.along_path.stepping import tabulate


def oscillator_tables(f_hz: float, zeta: float, c: float, step: float, length: float = 1.0,
                      stiffening: float = 0.0, points: int = 3):
    """FlexTables of one mode x'' + 2 zeta w x' + w^2 (1 + stiffening s / length) x = -c sddot
    (the torch's dx is x) on ``points`` path positions: time-invariant without ``stiffening``."""
    w = 2 * np.pi * f_hz
    k = points
    one = np.ones((k, 1, 1))
    s = np.linspace(0.0, length, k)
    K = (w * w * (1 + stiffening * s / length))[:, None, None]
    red = ReducedPath(s=s, M=one, C=2 * zeta * w * one, K=K,
                      inertial=np.concatenate([-c * np.ones((k, 1, 1)), np.zeros((k, 1, 1))], axis=1),
                      gravity=np.zeros((k, 1)), torch=np.tile(np.eye(6, 1)[None], (k, 1, 1)),
                      static_full=np.zeros((k, 6)), frequencies_hz=np.full((k, 1), f_hz),
                      basis=np.eye(1), first_mode_hz=f_hz, first_mode_damping=zeta)
    return tabulate(red, step)
