"""The reference diagram's tracking loop made stable by construction, and the watch that ends a run
that diverges anyway.

The loop is Drake's InverseDynamicsController on a discrete MultibodyPlant: tau = M(q) (qdd_d +
kp e + kd e') + bias, the actuation computed from the state at the start of each plant step.  On
each joint the error obeys e'' + kd e' + kp e = 0, and a step h of the discrete plant (velocity
first, then position: symplectic Euler) keeps it stable only while kd h < 2 and kp h^2 + 2 kd h < 4
(Jury's test on its characteristic polynomial z^2 - (2 - kd h - kp h^2) z + (1 - kd h)); its
frequency is right to (w h)^2 / 24.  So:

* the plant carries the drives' reflected rotor inertia I_m i^2 on each joint (:func:`add_rotor_inertia`)
  where the model file gives none, as the fast diagram's dynamics do (:class:`RobotDynamics`):
  without it a URDF's light wrist link alone carries the servo's stiffness, a loop orders of
  magnitude faster than the drive really is and than the plant's step resolves;
* the gains are the drives' servo on the joints (:func:`servo_gains`, M with the rotors);
* the plant step is the configured one unless the loop needs a shorter one: the largest h with
  w h <= :data:`LOOP_MARGIN` and kd h <= :data:`LOOP_MARGIN` for every joint (w = sqrt(kp)), a
  whole fraction of the structure's step so both stay on one time grid (:func:`loop_step`).

The structure (Newmark's average acceleration, unconditionally stable) is driven one way by the
plant's motion and feeds nothing back, so the loop's stability is the diagram's.  What can still
diverge (a model whose drives are far from its links, a seam through a singularity) is caught by
:class:`DivergenceWatch`, which ends the run with one line naming when, where and what.
"""
from __future__ import annotations

import numpy as np

from weld_robot.robot.dynamics import RobotDynamics

LOOP_MARGIN = 0.25          # w h and kd h at most this: 1/8 of the stability bound, frequency right to 0.3 %
DIVERGED = 20.0             # a joint faster than this many times its Eq 58 velocity limit has diverged


class DivergenceError(RuntimeError):
    """A reference simulation that diverged: the message names when, where and what."""


def add_rotor_inertia(plant, dyn: RobotDynamics) -> None:
    """Give each joint actuator of ``plant`` (finalised) the drives' reflected rotor inertia on its
    joint (the diagonal of G^T diag(I_m i^2) G, gear ratio 1) where the model file gives none."""
    reflected = np.diag(dyn.rotor_inertia)
    for a in plant.GetJointActuatorIndices():
        act = plant.get_joint_actuator(a)
        if act.default_rotor_inertia() <= 0:
            k = act.joint().velocity_start()
            act.set_default_gear_ratio(1.0)
            act.set_default_rotor_inertia(float(reflected[k]))


def servo_gains(M: np.ndarray, stiffness: np.ndarray, damping: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint gains kp (n,) 1/s^2 and kd (n,) 1/s of an inverse-dynamics loop, tau = M (qdd_d + kp e
    + kd e'), whose stiffness and damping on each joint, M_ii kp_i and M_ii kd_i, are the diagonal of
    the drives' reflected servo ``stiffness`` and ``damping`` (n, n) at the mass matrix M (n, n)."""
    m = np.diag(M)
    return np.diag(stiffness) / m, np.diag(damping) / m


def loop_step(kp: np.ndarray, kd: np.ndarray, configured: float, structure_step: float) -> float:
    """The plant step (s): ``configured`` when the loop of gains kp, kd (n,) is resolved at it
    (w h and kd h <= :data:`LOOP_MARGIN`), else the structure's step over the smallest whole number
    that resolves it."""
    kp, kd = np.asarray(kp, float), np.asarray(kd, float)
    rate = max(float(np.sqrt(np.max(kp))), float(np.max(kd)), 1e-12)
    need = LOOP_MARGIN / rate
    if configured <= need:
        return configured
    return structure_step / int(np.ceil(structure_step / need - 1e-9))


def loop_report(kp: np.ndarray, kd: np.ndarray, h: float) -> dict:
    """The loop's frequencies w (n,) rad/s, damping ratios (n,), the plant step and w h: what a
    candidate's record of the reference states about its stability."""
    w = np.sqrt(np.asarray(kp, float))
    return {"plant_step_s": h, "loop_frequency_rad_s": w, "loop_damping_ratio": np.asarray(kd, float) / (2 * w),
            "omega_h_max": float(w.max() * h), "kd_h_max": float(np.max(kd) * h), "margin": LOOP_MARGIN}


class DivergenceWatch:
    """Called after every simulator step with the root context: :class:`DivergenceError` when the
    plant's state is not finite or a joint runs faster than :data:`DIVERGED` times its velocity
    limit, or the structure's state is not finite; the message names the time, the seam position
    (the timing's ``s``) and the joint."""

    def __init__(self, plant, velocity_limit, s_port, structure=None) -> None:
        self.plant, self.limit = plant, np.asarray(velocity_limit, float)
        self.s_port, self.structure = s_port, structure

    def _where(self, root) -> str:
        try:
            s = float(self.s_port.Eval(self.s_port.get_system().GetMyContextFromRoot(root))[0])
            return f"s = {s:.4g} m along the seam"
        except Exception:                              # the seam position is a courtesy, never the error
            return "along the seam"

    def __call__(self, root) -> None:
        t = root.get_time()
        x = self.plant.GetPositionsAndVelocities(self.plant.GetMyContextFromRoot(root))
        n = self.plant.num_positions()
        v = x[n:]
        bad = ~np.isfinite(x)
        if bad.any():
            j = int(np.argmax(bad)) % n
            raise DivergenceError(f"the reference simulation diverged at t = {t:.4f} s ({self._where(root)}): joint "
                                  f"{j + 1}'s state is not finite; no result written")
        ratio = np.abs(v) / self.limit
        j = int(np.argmax(ratio))
        if ratio[j] > DIVERGED:
            raise DivergenceError(f"the reference simulation diverged at t = {t:.4f} s ({self._where(root)}): joint "
                                  f"{j + 1} turns at {v[j]:.3g} rad/s, {ratio[j]:.0f} x its limit; no result written")
        if self.structure is not None:
            ctx = self.structure.GetMyContextFromRoot(root)
            if not np.all(np.isfinite(ctx.get_discrete_state(0).get_value())):
                raise DivergenceError(f"the reference simulation diverged at t = {t:.4f} s ({self._where(root)}): the "
                                      "structure's state is not finite; no result written")
