"""Synthetic paths as plain tables (PathLimits) for the tests of the laws timed under Eq 58: a
straight line whose only limit is one joint's speed, and a curved two-joint path whose motor
torques carry inertia, centripetal, viscous and gravity terms (the viscous one binds, as drive 5's
does on the paper's seam).  Each table is written from closed forms, not from the code under test.
"""
from __future__ import annotations

import numpy as np

from weld_robot.trajectory.path_limits import PathLimits

BIG = 1e6


def line(length: float = 0.2, v_max: float = 0.15, a_max: float = BIG, k: int = 101) -> PathLimits:
    """A straight line driven by one joint, q = s (1 rad/m), with |qdot| <= v_max rad/s and
    |qddot| <= a_max rad/s^2; a second joint that does not move; torques that never bind.  Under a
    path jerk limit j its fastest rest-to-rest motion is the dual-S (v_max, a_max, j)."""
    s = np.linspace(0.0, length, k)
    one, zero = np.ones(k), np.zeros(k)
    q1 = np.stack([one, zero], axis=1)
    z = np.zeros((k, 2))
    return PathLimits(s, q1, z, 0.01 * q1, z, z, z, np.array([v_max, 1.0]), np.array([a_max, 1.0]),
                      np.array([BIG, BIG]))


def curved(length: float = 0.2, k: int = 201, warm: np.ndarray | None = None, wobble: float = 0.3,
           sway: float = 0.3) -> PathLimits:
    """Two joints along a curved path: q1(s) = q'(s) (rad/m) and q2 = dq'/ds in closed form,
    tau_a = I q', tau_b = I q'', tau_d = D q' (the viscous term), tau_g a gravity torque;
    ``wobble``: how much the first joint's rate q' varies along the path, ``sway`` its gravity
    torque, N m (and with both the speed the viscous torque allows)."""
    s = np.linspace(0.0, length, k)
    x = s / length
    q1 = np.stack([1.0 + wobble * np.sin(2 * np.pi * x), 0.5 * np.cos(np.pi * x)], axis=1)
    q2 = np.stack([wobble * 2 * np.pi / length * np.cos(2 * np.pi * x), -0.5 * np.pi / length * np.sin(np.pi * x)],
                  axis=1)
    inertia, damping = np.array([0.2, 0.1]), np.array([5.0, 2.0])
    gravity = np.stack([sway * np.cos(np.pi * x), -0.2 + 0.1 * x], axis=1)
    return PathLimits(s, q1, q2, inertia * q1, inertia * q2, damping * q1, gravity, np.array([2.0, 2.0]),
                      np.array([20.0, 20.0]), np.array([1.0, 0.8]), warm=warm)


def direct_ratios(law, limits: PathLimits, samples: int = 20001) -> dict[str, float]:
    """|quantity| / limit of a law at ``samples`` instants evenly over its motion, the tables
    interpolated linearly with numpy (not the code's own interpolation), and its jerk."""
    t = np.linspace(0.0, law.duration, samples)
    s, sd, sdd, jerk = law.evaluate(t)
    col = lambda name: np.stack([np.interp(s, limits.s, getattr(limits, name)[:, j]) for j in range(limits.joints)], 1)
    sd_, sdd_ = sd[:, None], sdd[:, None]
    speed = np.abs(col("q1") * sd_) / limits.velocity
    acc = np.abs(col("q1") * sdd_ + col("q2") * sd_**2) / limits.acceleration
    tau = np.abs(col("tau_a") * sdd_ + col("tau_b") * sd_**2 + col("tau_d") * sd_ + col("tau_g")) / limits.torque
    return {"speed": float(speed.max()), "acceleration": float(acc.max()), "torque": float(tau.max()),
            "jerk": float(np.abs(jerk).max()), "min_speed": float(sd.min()),
            "jerk_from_differences": float(np.abs(np.diff(sdd) / np.diff(t)).max())}
