"""modes.json and psd.png of a tap test's recording (:mod:`weld_robot.identification.modes`)."""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

from weld_robot.identification.modes import identify_modes
from weld_robot.identification.recording import read_recording
from weld_robot.identification.spectrum import welch_psd
from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save


def write_identification(recording: str | Path, out_dir: str | Path, max_modes: int = 4,
                         band: tuple[float, float] | None = None) -> list[dict]:
    """Identify the recording's dominant modes; write ``modes.json`` (a list of
    ``{frequency_hz, damping_ratio, amplitude, direction}``, strongest first, amplitude in m/s^2 at
    the start of the free decay) and ``psd.png`` (the Welch PSD summed over the axes, the modes
    marked); return the list."""
    rec = read_recording(recording)
    modes = identify_modes(rec.t, rec.acceleration, max_modes=max_modes, band=band)
    rows = [dc.asdict(m) for m in modes]
    out_dir = Path(out_dir)
    write_json(rows, out_dir / "modes.json")
    f, p = welch_psd(rec)
    fig, ax = plt.subplots(figsize=(8.5, 4))
    ax.semilogy(f[1:], p[1:], color="0.3", lw=1, label="Welch PSD, sum of x, y, z")
    for k, m in enumerate(modes):
        ax.axvline(m.frequency_hz, color=f"C{k}", ls="--", lw=1,
                   label=f"{m.frequency_hz:.3f} Hz, ζ {m.damping_ratio:.2%}, {m.amplitude:.3g} m/s²")
    ax.set_xlabel("frequency (Hz)"); ax.set_ylabel("PSD ((m/s²)²/Hz)")
    ax.set_title(f"tap test {Path(recording).name}: identified modes, strongest first")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    save(fig, out_dir / "psd.png")
    return rows
