"""modes.json and psd.png of a tap test's recording (:func:`weld_robot.studies.identification.identify_recording`)."""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save


def write_identification(recording: str | Path, modes: list, psd: tuple, out_dir: str | Path) -> list[dict]:
    """``modes.json`` (a list of ``{frequency_hz, damping_ratio, amplitude, direction,
    frequency_se_hz, damping_ratio_se}``, strongest first, amplitude in m/s^2 at the start of the
    free decay, the last two the standard errors) and ``psd.png`` (the Welch PSD
    summed over the axes, the modes marked); returns the list."""
    rows = [dc.asdict(m) for m in modes]
    out_dir = Path(out_dir)
    write_json(rows, out_dir / "modes.json")
    f, p = psd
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
