"""The one shape of a simulated candidate's data: every diagram's logs become a CandidateRecord."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

#: the record's time series, each logged from the diagram port of the same name
QUANTITIES = ("s", "sdot", "sddot", "q", "v", "a", "motor_torque", "motor_power",
              "torch_total", "torch_vibration", "torch_quasi_static")


@dc.dataclass(frozen=True)
class CandidateRecord:
    """What one candidate did, sampled on one time base ``t``.

    Path: s (m,) m, sdot m/s, sddot m/s^2.  Joints: q, v, a (m, n) rad, rad/s, rad/s^2.  Drives:
    motor_torque (m, n) N m (motor side), motor_power (m, n) W.  Torch (m, 6)
    [dx, dy, dz m; rx, ry, rz rad]: torch_total, the elastic displacement; torch_vibration, its
    motion-induced part (total minus the static gravity deflection at the current pose);
    torch_quasi_static, the static response to the motion's inertial load (the part of the
    vibration that follows the load without ringing).

    ``duration`` is the motion's T (s); samples after it form the hold after the stop.
    ``cruise`` is the law's constant-speed phase (t0, t1) s, None if it has none.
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

    def check_finite(self) -> None:
        """RuntimeError naming the first quantity with a non-finite value."""
        for name in QUANTITIES:
            if not np.all(np.isfinite(getattr(self, name))):
                raise RuntimeError(f"simulation produced non-finite {name}")


def records_from_logs(t: np.ndarray, logs: dict[str, np.ndarray], laws: list, t_ends: list[float]
                      ) -> list[CandidateRecord]:
    """Split a batch's logs (each (m, N k), candidate by candidate) into one record per candidate
    (its law: duration and constant-speed phase), each kept up to its own ``t_end`` (its motion
    plus the hold)."""
    count = len(laws)
    per = {name: logs[name].reshape(len(t), count, -1) for name in QUANTITIES}
    out = []
    for c, (law, t_end) in enumerate(zip(laws, t_ends)):
        m = int(np.searchsorted(t, t_end + 1e-9, side="right"))
        fields = {name: (per[name][:m, c, 0] if name in ("s", "sdot", "sddot") else per[name][:m, c])
                  for name in QUANTITIES}
        out.append(CandidateRecord(t=t[:m], duration=float(law.duration), cruise=law.cruise(), **fields))
    return out
