"""A tap test's recording read and its modes identified (:mod:`weld_robot.identification`), with
the spectrum its figure shows."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.identification.modes import IdentifiedMode, identify_modes
from weld_robot.identification.recording import read_recording
from weld_robot.identification.spectrum import welch_psd


def identify_recording(recording: str | Path, max_modes: int = 4, band: tuple[float, float] | None = None,
                       start: float | None = None) -> tuple[list[IdentifiedMode], tuple[np.ndarray, np.ndarray]]:
    """The recording's dominant modes (strongest first) and its Welch PSD summed over the axes
    (frequencies Hz, PSD (m/s^2)^2/Hz).  ``start`` (s): the free decay's, default found from the
    recording.  ValueError (one line) for a file that cannot be read or identified."""
    rec = read_recording(recording)
    modes = identify_modes(rec.t, rec.acceleration, max_modes=max_modes, band=band, start=start)
    return modes, welch_psd(rec)
