"""What a plan compensates, as typed records (a plan's ``compensation``), and their report: the
dict that candidate.json, plan.json and path_error.json carry."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

STATIC_DEFINITION = (
    "the commanded torch path is the seam minus the predicted static gravity sag of the torch at the "
    "commanded pose (fixed point), the sag computed with the structure's stiffness times plan_stiffness_scale; "
    "the path error is measured on the nominal model")
DYNAMIC_DEFINITION = (
    "; and the joints add D(s) u(t), u = [sddot, sdot^2, sdot], D = -J^+ Q / plan_stiffness_scale, which moves "
    "the rigid torch by minus its quasi-static deflection Q u under the motion's load; a law whose jerk "
    "jumps is followed as its moving average over feedforward_window_s (the same peaks, the jerk continuous, "
    "that much longer), so that the commanded rates do not step; Eq 57 (Ob3) and the vibration metrics measure the structure's deflection relative to the "
    "commanded pose, which the feed-forward leaves: the path error is what it reduces")
STEPS_DEFINITION = (
    "the steps of the commanded joint rates at the law's breakpoints (zero for a jerk-continuous law, as a "
    "dynamically compensated plan follows)")


STATIC_LEFT_WHERE = (
    "static_error_left is the fixed point's own residual, the sag minus the correction at the structure tables' "
    "grid points only, on the model the plan was compensated on: it goes to zero as the fixed point converges.  "
    "The path error's static part (path_error_static_max_mm) is the torch's static deviation at every sample "
    "along the seam on the nominal model: it adds what the interpolation of the correction between those grid "
    "points leaves, and any plan_stiffness_scale's error, so it is the figure the weld sees.")


@dc.dataclass(frozen=True)
class StaticCompensation:
    """The static compensation's fixed point: the plan stiffness scale (-), the iterations, the
    last change (m or rad) and whether it fell below the tolerance, the static error it leaves on
    the nominal model at the structure tables' grid points (mm, mrad: between them the path
    error's static part adds the interpolation) and the corrected sag at the seam's start,
    middle and end (mm)."""
    plan_stiffness_scale: float
    iterations: int
    last_change: float
    converged: bool
    static_error_left_max_mm: float
    static_error_left_max_mrad: float
    corrected_sag_mm: tuple[float, float, float]

    @classmethod
    def of(cls, scale: float, changes: list[float], tol: float, sag: np.ndarray, c: np.ndarray,
           k: int) -> "StaticCompensation":
        """The record of a fixed point: its changes per iteration, the sag (k, 6) at the last
        commanded pose and the correction c (k, 6) commanded there."""
        left = sag - c
        norm = lambda x: float(np.linalg.norm(x) * 1e3)
        return cls(scale, len(changes), changes[-1], changes[-1] < tol,
                   float(np.linalg.norm(left[:, :3], axis=1).max() * 1e3),
                   float(np.linalg.norm(left[:, 3:], axis=1).max() * 1e3),
                   (norm(sag[0, :3]), norm(sag[k // 2, :3]), norm(sag[-1, :3])))


@dc.dataclass(frozen=True)
class FeedforwardSteps:
    """The steps of the dynamic compensation's joint rates at a law's jerk switches: the largest
    per joint (n,) rad/s and over Eq 58's velocity limits (n,)."""
    max_rad_s: np.ndarray
    over_velocity_limit: np.ndarray


@dc.dataclass(frozen=True)
class CompensationRecord:
    """A plan's compensation: its mode (none | static | dynamic) and, unless none, the static
    fixed point it rests on."""
    mode: str = "none"
    static: StaticCompensation | None = None

    def as_dict(self, steps: FeedforwardSteps | None = None) -> dict:
        """The report: the mode, the fixed point's record and its definition in words, and with
        ``steps`` the feed-forward's rate steps at a law's jerk switches."""
        if self.static is None:
            return {"mode": self.mode}
        st = self.static
        start, middle, end = st.corrected_sag_mm
        out = {"mode": self.mode, "plan_stiffness_scale": st.plan_stiffness_scale, "iterations": st.iterations,
               "last_change": st.last_change, "converged": st.converged,
               "static_error_left_max_mm": st.static_error_left_max_mm,
               "static_error_left_max_mrad": st.static_error_left_max_mrad,
               "static_error_left_where": STATIC_LEFT_WHERE,
               "corrected_sag_mm": {"start": start, "middle": middle, "end": end},
               "definition": STATIC_DEFINITION + (DYNAMIC_DEFINITION if self.mode == "dynamic" else "")}
        if steps is not None:
            out["feedforward_rate_steps"] = {"max_rad_s": steps.max_rad_s,
                                             "over_velocity_limit": steps.over_velocity_limit,
                                             "definition": STEPS_DEFINITION}
        return out
