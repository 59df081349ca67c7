"""The one shape of a simulated candidate's data: every diagram's logs become a CandidateRecord."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

#: the record's time series, each logged from the diagram port of the same name
QUANTITIES = ("s", "sdot", "sddot", "q", "v", "a", "motor_torque", "motor_power",
              "torch_total", "torch_vibration", "torch_quasi_static")


@dc.dataclass(frozen=True)
class DriveSamples:
    """The drives over the motion [0, T], sampled densely and at the law's breakpoints
    (:func:`weld_robot.along_path.rigid.drive_samples`) instead of at the structure's pieces:
    t (K,) s (repeated instants: a breakpoint's two sides); q, v, a (K, n) rad, rad/s, rad/s^2;
    motor_torque (K, n) N m (motor side); motor_power (K, n) W.  Energy (Eq 56) and Eq 58's
    constraints are taken from these when a record has them."""
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    motor_torque: np.ndarray
    motor_power: np.ndarray


@dc.dataclass(frozen=True)
class CandidateRecord:
    """What one candidate did, sampled on one time base ``t``.

    Path: s (m,) m, sdot m/s, sddot m/s^2.  Joints: q, v, a (m, n) rad, rad/s, rad/s^2.  Drives:
    motor_torque (m, n) N m (motor side), motor_power (m, n) W.  Torch (m, 6)
    [dx, dy, dz m; rx, ry, rz rad]: torch_total, the elastic displacement; torch_vibration, its
    motion-induced part (total minus the static gravity deflection at the current pose);
    torch_quasi_static, the static response to the motion's inertial load (the part of the
    vibration that follows the load without ringing).

    ``duration`` is the motion's T (s); samples after it form the hold after the stop, up to
    ``end`` (s; the last sample may lie beyond it: the metrics interpolate there).
    ``cruise`` is the law's constant-speed phase (t0, t1) s, None if it has none.
    ``ringing``: (int |o|^2 dt over the weld window, int |o|^2 dt over the hold after the stop)
    m^2 s, o the torch's oscillatory deviation (translation), integrated exactly over the fast
    diagram's pieces (the windows of :meth:`LawBatch.ringing_windows`); None where the diagram
    does not integrate them (the reference diagram: the metrics then integrate the samples).
    ``drives``: the drives sampled densely over the motion (:class:`DriveSamples`), None where the
    record's own samples are dense (the reference diagram's).  ``motion_moments`` (2, 6): [int e
    dt, int e^2 dt] over the motion [0, T] per torch component, e = torch_vibration (m s, m^2 s;
    rad s, rad^2 s), integrated exactly over the fast diagram's pieces; None where the diagram
    does not (Eq 57 then integrates the samples).
    """
    t: np.ndarray
    s: np.ndarray
    sdot: np.ndarray
    sddot: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    motor_torque: np.ndarray
    motor_power: np.ndarray
    torch_total: np.ndarray
    torch_vibration: np.ndarray
    torch_quasi_static: np.ndarray
    duration: float
    cruise: tuple[float, float] | None = None
    end: float | None = None
    ringing: tuple[float, float] | None = None
    drives: DriveSamples | None = None
    motion_moments: np.ndarray | None = None

    def drives_of(self, keep: np.ndarray) -> DriveSamples:
        """The record's own samples of the drives where ``keep`` (m,) holds."""
        return DriveSamples(self.t[keep], self.q[keep], self.v[keep], self.a[keep], self.motor_torque[keep],
                            self.motor_power[keep])

    def check_finite(self) -> None:
        """RuntimeError naming the first quantity with a non-finite value."""
        for name in QUANTITIES:
            if not np.all(np.isfinite(getattr(self, name))):
                raise RuntimeError(f"simulation produced non-finite {name}")
        if self.motion_moments is not None and not np.all(np.isfinite(self.motion_moments)):
            raise RuntimeError("simulation produced non-finite motion_moments (Eq 57's integrals)")
        if self.drives is not None and not all(np.all(np.isfinite(getattr(self.drives, f.name)))
                                               for f in dc.fields(self.drives)):
            raise RuntimeError("the drives' dense samples have non-finite values")


def records_from_logs(t: np.ndarray, logs: dict[str, np.ndarray], laws: list, t_ends: list[float],
                      samples: int = 1) -> list[CandidateRecord]:
    """Split a batch's logs (each (m, N S k), candidate by candidate, then sample by sample) into
    one record per candidate (its law: duration and constant-speed phase), each kept up to its own
    ``t_end`` (its motion plus the hold).  With a ``t`` log (the fast diagram's sample instants),
    the samples within each logged step become the record's time base: those before 0 (the
    first step's, at rest) and repeated instants are dropped.  With a ``ringing_integrals`` log,
    each record carries its ringing integrals, and Eq 57's moments where the log has them (more
    than the two ringing integrals per candidate)."""
    count = len(laws)
    if "t" in logs:
        times = logs["t"].reshape(len(t), count, samples).transpose(1, 0, 2).reshape(count, -1)
    else:
        times = np.broadcast_to(t, (count, len(t)))
        samples = 1
    per = {name: logs[name].reshape(len(t), count, samples, -1).transpose(1, 0, 2, 3).reshape(count, len(t) * samples, -1)
           for name in QUANTITIES}
    ringing = logs["ringing_integrals"][-1].reshape(count, -1) if "ringing_integrals" in logs else None
    moments = ringing is not None and ringing.shape[1] > 2
    out = []
    for c, (law, t_end) in enumerate(zip(laws, t_ends)):
        tc = times[c]
        after = np.flatnonzero(tc >= t_end - 1e-9)
        last = tc[after[0]] if after.size else tc[-1]
        keep = (tc >= -1e-12) & (tc <= last + 1e-12) & np.r_[True, np.diff(tc) > 1e-12]
        fields = {name: (per[name][c, keep, 0] if name in ("s", "sdot", "sddot") else per[name][c, keep])
                  for name in QUANTITIES}
        out.append(CandidateRecord(t=np.maximum(tc[keep], 0.0), duration=float(law.duration), cruise=law.cruise(),
                                   end=float(t_end), **fields,
                                   ringing=None if ringing is None else (float(ringing[c, 0]), float(ringing[c, 1])),
                                   motion_moments=ringing[c, 2:].reshape(2, 6) if moments else None))
    return out
