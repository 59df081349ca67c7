"""Joint samples as a controller interpolates them, and whether the samples agree with themselves.

A controller that loads a trajectory of samples (t_k, q_k, qd_k, qdd_k) builds polynomial segments
between them (ROS 2's ``joint_trajectory_controller``: a quintic from positions, velocities and
accelerations when all three are given, a cubic from positions and velocities otherwise), so the
motion the drives are asked for is the interpolant, not the samples:

* :func:`quintic` : per joint, the quintic Hermite segments matching q, qd, qdd at both ends
  (scipy's :class:`BPoly.from_derivatives`);
* :func:`cubic` : the cubic Hermite segments matching q and qd (Drake's
  ``PiecewisePolynomial.CubicHermite``);
* :func:`interpolation_peaks` : each interpolant's largest |qd| and |qdd| per joint, evaluated
  densely between the samples, against Eq 58's velocity and acceleration limits;
* :func:`sample_consistency` : the samples against their own central differences (qd against the
  difference of q, qdd against that of qd), as a fraction of each limit: samples whose rates do
  not agree with their positions are interpolated into accelerations the samples never show.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.trajectories import PiecewisePolynomial
from scipy.interpolate import BPoly

KINDS = ("quintic", "cubic")
PER_SEGMENT = 16        # evaluation points inside each segment, besides its ends


def _check(t: np.ndarray, *arrays: np.ndarray) -> None:
    if t.ndim != 1 or len(t) < 2 or not np.all(np.diff(t) > 0):
        raise ValueError(f"sample times must be increasing (m >= 2,); got shape {t.shape}")
    for a in arrays:
        if a.shape[0] != len(t) or a.ndim != 2 or not np.all(np.isfinite(a)):
            raise ValueError(f"samples must be finite (m, n) with m = {len(t)}; got {a.shape}")


def quintic(t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> list[BPoly]:
    """One quintic Hermite interpolant per joint (n,) from samples t (m,) s, q, qd, qdd (m, n)."""
    t, q, qd, qdd = (np.asarray(a, float) for a in (t, q, qd, qdd))
    _check(t, q, qd, qdd)
    return [BPoly.from_derivatives(t, np.stack([q[:, j], qd[:, j], qdd[:, j]], axis=1)) for j in range(q.shape[1])]


def cubic(t: np.ndarray, q: np.ndarray, qd: np.ndarray) -> PiecewisePolynomial:
    """The cubic Hermite interpolant (n-vector valued) from samples t (m,) s, q, qd (m, n)."""
    t, q, qd = (np.asarray(a, float) for a in (t, q, qd))
    _check(t, q, qd)
    return PiecewisePolynomial.CubicHermite(t, q.T, qd.T)


def dense_times(t: np.ndarray, per_segment: int = PER_SEGMENT) -> np.ndarray:
    """The sample times and ``per_segment`` evenly spaced points inside each interval (sorted)."""
    t = np.asarray(t, float)
    inner = t[:-1, None] + np.diff(t)[:, None] * (np.arange(1, per_segment + 1) / (per_segment + 1))
    return np.sort(np.concatenate([t, inner.ravel()]))


def evaluate(kind: str, t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
             at: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, qd, qdd (len(at), n) of the ``kind`` interpolant of the samples at times ``at``."""
    if kind == "quintic":
        polys = quintic(t, q, qd, qdd)
        return tuple(np.column_stack([p.derivative(k)(at) if k else p(at) for p in polys]) for k in range(3))
    if kind == "cubic":
        pp = cubic(t, q, qd)
        return tuple(np.asarray((pp.derivative(k) if k else pp).vector_values(list(at))).T for k in range(3))
    raise ValueError(f"interpolation {kind!r}: choose one of {', '.join(KINDS)}")


@dc.dataclass(frozen=True)
class Peaks:
    """An interpolant's largest |qd| rad/s and |qdd| rad/s^2 per joint (n,) and where (s)."""
    kind: str
    velocity: np.ndarray
    acceleration: np.ndarray
    velocity_at_s: np.ndarray
    acceleration_at_s: np.ndarray


def interpolation_peaks(t, q, qd, qdd, kinds=KINDS, per_segment: int = PER_SEGMENT) -> list[Peaks]:
    """Each interpolant's peaks, evaluated at the samples and ``per_segment`` points inside every
    interval (a quintic segment's acceleration is a cubic: 16 points find its peak within a
    fraction of a per cent of the segment's own change)."""
    at = dense_times(t, per_segment)
    out = []
    for kind in kinds:
        _, v, a = evaluate(kind, t, q, qd, qdd, at)
        iv, ia = np.abs(v).argmax(axis=0), np.abs(a).argmax(axis=0)
        cols = np.arange(v.shape[1])
        out.append(Peaks(kind, np.abs(v)[iv, cols], np.abs(a)[ia, cols], at[iv], at[ia]))
    return out


def sample_consistency(t, q, qd, qdd) -> dict[str, np.ndarray]:
    """The largest disagreement per joint (n,) of the samples' rates with the central difference
    of their positions (``velocity``, rad/s) and of their accelerations with that of their rates
    (``acceleration``, rad/s^2), over the interior samples (the differences' own error is of
    order h^2 times the third derivative)."""
    t, q, qd, qdd = (np.asarray(a, float) for a in (t, q, qd, qdd))
    _check(t, q, qd, qdd)
    if len(t) < 3:
        return {"velocity": np.zeros(q.shape[1]), "acceleration": np.zeros(q.shape[1])}
    dt = (t[2:] - t[:-2])[:, None]
    return {"velocity": np.abs((q[2:] - q[:-2]) / dt - qd[1:-1]).max(axis=0),
            "acceleration": np.abs((qd[2:] - qd[:-2]) / dt - qdd[1:-1]).max(axis=0)}


def limits_report(t, q, qd, qdd, velocity_limit, acceleration_limit) -> dict:
    """The samples as controllers interpolate them against Eq 58's velocity and acceleration
    limits (n,) rad/s, rad/s^2: each interpolant's peaks per joint and over the limits, whether it
    stays within them, and the samples' agreement with their central differences over the limits
    (what plan.json and a check report)."""
    vl, al = np.asarray(velocity_limit, float), np.asarray(acceleration_limit, float)
    out = {"per_segment_points": PER_SEGMENT}
    within = True
    for p in interpolation_peaks(t, q, qd, qdd):
        ok = bool(np.all(p.velocity <= vl) and np.all(p.acceleration <= al))
        within &= ok
        out[p.kind] = {"within_limits": ok,
                       "velocity_max_rad_s": p.velocity, "velocity_over_limit": p.velocity / vl,
                       "velocity_max_at_s": p.velocity_at_s,
                       "acceleration_max_rad_s2": p.acceleration, "acceleration_over_limit": p.acceleration / al,
                       "acceleration_max_at_s": p.acceleration_at_s}
    c = sample_consistency(t, q, qd, qdd)
    out["within_limits"] = within
    out["sample_consistency"] = {"velocity_over_limit": c["velocity"] / vl, "acceleration_over_limit": c["acceleration"] / al,
                                 "definition": "largest |qd - central difference of q| and |qdd - central difference "
                                               "of qd| over the interior samples, per joint, over its limit"}
    out["definition"] = ("quintic: per joint, the quintic Hermite segments through q, qd, qdd at consecutive samples "
                         "(what ROS 2's joint_trajectory_controller builds from positions, velocities and "
                         "accelerations); cubic: the cubic Hermite segments through q, qd; peaks at the samples and "
                         f"{PER_SEGMENT} points inside each interval")
    return out


def breaking(report: dict) -> str:
    """One phrase naming the worst limit an interpolant of :func:`limits_report` breaks ('' none)."""
    worst = ("", 1.0)
    for kind in KINDS:
        r = report[kind]
        for what, unit in (("velocity", "rad/s"), ("acceleration", "rad/s^2")):
            ratio = np.asarray(r[f"{what}_over_limit"], float)
            j = int(np.argmax(ratio))
            if ratio[j] > worst[1]:
                peak = np.asarray(r[f"{what}_max_rad_s" + ("2" if what == "acceleration" else "")], float)[j]
                at = np.asarray(r[f"{what}_max_at_s"], float)[j]
                worst = (f"the {kind} interpolation's joint {j + 1} {what} reaches {peak:.4g} {unit} at t = "
                         f"{at:.4g} s ({ratio[j]:.3g} x its limit)", ratio[j])
    return worst[0]
