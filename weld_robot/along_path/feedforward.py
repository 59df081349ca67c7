"""Dynamic deflection compensation as a joint feed-forward (numpy; the arm's mass matrices and
gravity gradients from its dynamics, :func:`rigid_gradients`).

The structure deflects quasi-statically by Q(s) u at the torch, u = [sddot, sdot^2, sdot] (Q: the
static response of the torch to the motion's inertial load, (6, 3) per unit u).  The plan adds to
the joints the correction dq(t) = D(s) u(t), D = -J^+ Q (J the torch's rigid Jacobian, (6, n);
for a 6-joint arm J D = -Q exactly), so that the rigid torch moves by -Q u against it.

What that does to the structure (:func:`weld_robot.along_path.stepping.tabulate`): dq's inertial
load is -M Psi dq'' (Psi the joints' rigid displacement field on the Ritz basis).  In the
coordinates y_a = y + Psi dq, which move with the commanded joints, the load is instead the pull of
the servo on its moved set point, K Psi dq + C Psi dq' (y the elastic coordinates relative to the
commanded pose), so the stepping stays exact for the laws' piecewise-polynomial u, and dq'' never
appears (the law's jerk switches make it impulsive: dq' steps by D [delta jerk, 0, 0] there, the
drives follow the step through their servo).  Because the correction moves the structure's base
the way its own quasi-static deflection would, it cancels most of the oscillation too, not only the
quasi-static part: for one mode seen at the torch the cancellation is exact (x_r = x_seam - delta_qs
makes the mode's equation homogeneous).  Neglected: the correction's Coriolis and centrifugal loads
(terms in qdot dq'), the change of M, K and Psi with dq (dq is milliradians), Psi's change
along the path within dq's own time scale (d/dt Psi dq = Psi dq' + Psi' sdot dq),
and the gravity sag's change with the pose dq moves to (micrometres at the fast point, largest
in the acceleration phases: docs/results.md).  Correcting it would make D = -(J + dsag/dq)^+ Q,
at 7 full-model solves per grid point.

The plan's joints: q(s) + D(s) u(t), with rates and accelerations from the law's derivatives
(:meth:`Feedforward.motion`).  dq' = D u' + D' sdot u holds the law's jerk (u' = [sdddot, ...]):
under a law whose jerk jumps (a dual-S at its switches) the commanded rates would step by D
[delta jerk, 0, 0] and the accelerations hold impulses, which a controller interpolating the
samples turns into accelerations far beyond the limits.  So a dynamically compensated plan follows
the law averaged twice over W / 2 (:func:`jerk_continuous`, W the scenario's
``compensation.feedforward_window``): a moving average keeps the law's peak speed, acceleration
and jerk (it averages them); twice, it makes the jerk and the snap continuous (the jerk's jumps
become smooth ramps over W, and so the rate steps and the accelerations' jumps are gone) and adds
W to the duration.  The path and the feed-forward follow that one law, so the cancellation above
holds as it did (it is exact for any u), the structure's load stays piecewise polynomial in time
and the fast diagram steps it exactly as before (the averaged law's breakpoints are its pieces);
the rate steps become smooth ramps over W, an added acceleration of at most 2 D [delta jerk,
0, 0] / W.  A law
whose acceleration jumps would step the joints themselves and is refused
(:meth:`Feedforward.check_law`).
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from scipy.interpolate import CubicSpline

from weld_robot.along_path.grid import lerp
from weld_robot.robot.dynamics import RobotDynamics, motor_power, motor_speed, motor_torque
from weld_robot.trajectory.corrected import proportional_motion
from weld_robot.trajectory.profile import PiecewiseProfile
from weld_robot.trajectory.shapers import Averaged


def joint_feedforward(jacobian: np.ndarray, quasi: np.ndarray) -> np.ndarray:
    """D (k, n, 3) = -J^+ Q: the joint correction per unit u that moves the rigid torch by minus
    its quasi-static deflection, from the torch Jacobians (k, 6, n) and the quasi-static torch
    maps (k, 6, 3) at grid points."""
    return -np.linalg.pinv(jacobian) @ quasi


def law_derivatives(law, t: np.ndarray) -> np.ndarray:
    """s and its first four time derivatives (5, m) of a law at times t (m,) (snap from the law's
    own polynomial pieces; zero outside [0, T] and, for a piecewise-cubic law, inside its pieces:
    the impulses at its jerk switches are not part of it)."""
    t = np.asarray(t, float)
    s, sd, sdd, sddd = (np.asarray(x, float) for x in law.evaluate(t))
    k = np.clip(np.searchsorted(law.breaks, t, side="right") - 1, 0, len(law.coeffs) - 1)
    c = law.coeffs[k]
    tau = t - law.breaks[k]
    snap = np.zeros_like(t)
    for p in range(4, c.shape[-1]):
        snap = snap + p * (p - 1) * (p - 2) * (p - 3) * c[:, p] * tau ** (p - 4)
    inside = (t >= law.breaks[0]) & (t <= law.breaks[-1])
    return np.stack([s, sd, sdd, sddd, np.where(inside, snap, 0.0)])


def _jumps(law, derivative: int) -> tuple[np.ndarray, np.ndarray]:
    """The law's breakpoints (K,) s and the jump of its ``derivative``-th time derivative there
    (K,): right limit minus left limit."""
    b = np.asarray(law.breaks, float)
    eps = 1e-9 * max(1.0, float(b[-1]))
    return b, np.asarray(law.evaluate(b + eps)[derivative], float) - np.asarray(law.evaluate(b - eps)[derivative], float)


def jerk_continuous(law: PiecewiseProfile, window: float) -> PiecewiseProfile:
    """The law a feed-forward follows: ``law`` itself when its jerk and snap are continuous, else
    its moving average over ``window`` / 2 s taken twice (:class:`Averaged`: the same peaks, the
    jerk's jumps turned into smooth ramps over ``window`` s, and the snap continuous, so that the
    commanded joint accelerations D u'' + ... are continuous too; ``window`` s longer)."""
    b = np.asarray(law.breaks, float)
    eps = 1e-9 * max(1.0, float(b[-1]))
    after, before = law_derivatives(law, b + eps), law_derivatives(law, b - eps)
    scale = max(1.0, float(np.abs(after[3:]).max()), float(np.abs(before[3:]).max()))
    if np.abs(after[3:] - before[3:]).max() <= 1e-5 * scale:
        return law
    return Averaged(Averaged(law, 0.5 * window), 0.5 * window)


def rigid_gradients(dyn: RobotDynamics, q: np.ndarray, step: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The arm's mass matrices M (k, n, n) kg m^2 and gravity-torque gradients dg/dq (k, n, n)
    N m/rad (central differences of ``step`` rad) at joint angles q (k, n): what a small joint
    correction adds to the joint torques, M dq'' + D_m dq' + dg/dq dq."""
    n = q.shape[1]
    ctx = dyn.plant.CreateDefaultContext()
    zero, mass, grad = np.zeros(n), [], []
    for qk in q:
        dyn.set_state(ctx, qk)
        mass.append(np.column_stack([dyn.joint_torques(ctx, e, gravity=False, damping=False) for e in np.eye(n)]))
        cols = []
        for e in np.eye(n):
            g = []
            for sign in (1.0, -1.0):
                dyn.set_state(ctx, qk + sign * step * e)
                g.append(dyn.joint_torques(ctx, zero, gravity=True, damping=False))
            cols.append((g[0] - g[1]) / (2 * step))
        grad.append(np.column_stack(cols))
    return np.array(mass), np.array(grad)


class Feedforward:
    """D(s) (k, n, 3) on grid points s (k,), a cubic spline in s (its first two derivatives exist
    for the rates and accelerations), with the arm's mass matrices and gravity gradients there
    (:func:`rigid_gradients`, interpolated linearly) for the torques it adds."""

    def __init__(self, s: np.ndarray, joint: np.ndarray, dyn: RobotDynamics, q: np.ndarray) -> None:
        self.s, self.joint = np.asarray(s, float), np.asarray(joint, float)
        if self.joint.shape[0] != len(self.s) or self.joint.shape[2] != 3:
            raise ValueError(f"a feed-forward needs D (k, n, 3) on k = {len(self.s)} points; got {self.joint.shape}")
        self._spline = CubicSpline(self.s, self.joint, axis=0, bc_type="natural")
        self.mass, self.gravity_gradient = rigid_gradients(dyn, np.asarray(q, float))
        self._damping, self._G, self._G_inv_T, self._ratio = dyn.damping, dyn.G, dyn.G_inv_T, dyn.ratio

    def add_to(self, record, law):
        """The record of a motion along the tabulated path (rigid q, v, a, motor torque and power
        of q(s)) with this feed-forward's joint motion and torques added (smooth part)."""
        d = law_derivatives(law, record.t)
        dq, dqd, dqdd = self.motion(d)
        M, dG = lerp(self.s, self.mass, d[0]), lerp(self.s, self.gravity_gradient, d[0])
        mv = lambda A, x: np.einsum("mij,mj->mi", A, x)
        tau = mv(M, dqdd) + dqd @ self._damping.T + mv(dG, dq)
        v = record.v + dqd
        torque = record.motor_torque + motor_torque(tau, self._G_inv_T, self._ratio)
        return dc.replace(record, q=record.q + dq, v=v, a=record.a + dqdd, motor_torque=torque,
                          motor_power=motor_power(torque, motor_speed(v, self._G, self._ratio)))

    def motion(self, d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """dq, dq', dq'' (m, n) rad, rad/s, rad/s^2 at the path's s and its derivatives (5, m)
        (:func:`law_derivatives`); dq'' without the impulses at jerk switches."""
        return proportional_motion(self._spline, np.clip(d[0], self.s[0], self.s[-1]), *d[1:])

    def check_law(self, law) -> None:
        """ValueError when the law's acceleration jumps (a trapezoid's): the correction D u would
        step the commanded joint angles there (the torch's rigid pose by D's share of the jump)."""
        b, jump = _jumps(law, 2)
        jump = np.abs(jump)
        k = int(np.argmax(jump))
        if jump[k] > 1e-6 * max(1.0, float(np.abs(law.evaluate(b)[2]).max())):
            raise ValueError(f"the dynamic compensation needs a law whose acceleration is continuous: "
                             f"{type(law).__name__}'s jumps by {jump[k]:.3g} m/s^2 at t = {b[k]:.4g} s, which "
                             "would step the commanded joints (a jerk-limited law: double_s and its variants, quintic)")

    def velocity_steps(self, law) -> np.ndarray:
        """The steps of dq' (K, n) rad/s at the law's breakpoints, where its jerk jumps."""
        b, jump = _jumps(law, 3)
        s = np.clip(np.asarray(law.evaluate(b)[0], float), self.s[0], self.s[-1])
        return self._spline(s)[:, :, 0] * jump[:, None]
