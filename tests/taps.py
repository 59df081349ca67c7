"""Synthetic tap tests on a known structure: the reference of the calibration tests.

The modes a hammer at the torch would see (torch translation at least 5 % of the largest, the
lowest first) of a structure the calibration is not told, each with the model's own natural
frequency, modal damping ratio phi^T C phi / (2 w) and torch direction in the torch frame (the
sensor rides on the torch), recorded by ``synthetic_recording`` with white noise.  Each mode's
amplitude is its torch participation (0.05-1), so that the modes the torch sees stand above 1 %
noise; the tap's own spectrum is not modelled.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from weld_robot.flex.modal import VISIBLE, natural_modes, torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.identification.recording import synthetic_recording, write_recording


def torch_modes(model: FlexModel, q, count: int = 3) -> list[tuple[float, float, float, np.ndarray]]:
    """The first ``count`` modes the torch sees at q: (frequency Hz, damping ratio, amplitude =
    torch participation, direction (3,) in the torch frame)."""
    q = np.asarray(q, float)
    S = model.matrices(q)
    f, phi = natural_modes(S.M, S.K, 12)
    part = torch_participation(phi, S.torch_map)
    arm = model.dyn.arm
    R = arm.pose(arm.context(q)).rotation().matrix()
    seen = [i for i in np.argsort(f) if part[i] >= VISIBLE][:count]
    return [(float(f[i]), float(phi[:, i] @ S.C @ phi[:, i] / (4 * np.pi * f[i])), float(part[i]),
             R.T @ S.torch_map[:3] @ phi[:, i]) for i in seen]


def tap_file(path: Path, modes, seed: int, noise: float = 0.01, duration: float = 6.0,
             rate_hz: float = 500.0) -> Path:
    """A recording of ``modes`` (see :func:`torch_modes`) written to ``path`` (CSV t,ax,ay,az)."""
    return write_recording(synthetic_recording(modes, duration, rate_hz, noise, seed), path)


def scenario_with(base: Path, path: Path, measurements: dict, **fields) -> Path:
    """``base`` (a scenario file) with its robot's files made absolute, ``measurements`` and any
    other top-level ``fields`` set, written to ``path``."""
    raw = yaml.safe_load(Path(base).read_text())
    for key in ("model", "params"):
        if raw["robot"].get(key):
            raw["robot"][key] = str((Path(base).parent / raw["robot"][key]).resolve())
    if raw.get("structure", "auto") != "auto":
        raw["structure"] = str((Path(base).parent / raw["structure"]).resolve())
    raw.update(fields)
    raw["measurements"] = measurements
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path
