"""path_error.json and path_error.png: the torch path error along the seam, without and with the
static and the dynamic deflection compensation (:mod:`weld_robot.studies.on_seam`)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save


def same_points(points: dict) -> dict[str, str]:
    """Each distinct point's first name and its label, the names of every point with the same
    limits joined ("scheme B = scheme C": one curve, not one hidden under the other)."""
    labels: dict[str, str] = {}
    for name, x in points.items():
        first = next((n for n in labels if np.allclose(points[n], x, rtol=1e-12, atol=0)), None)
        if first is None:
            labels[name] = name
        else:
            labels[first] += f" = {name}"
    return labels


def plot_path_error(records: dict, sag: tuple[np.ndarray, np.ndarray], path: Path, corrections: dict,
                    labels: dict[str, str] | None = None) -> Path:
    """|torch position error| along the seam (mm; a log scale where the lines span a factor of ten
    or more) of each point, uncompensated and compensated, with the static sag; ``corrections``
    maps a mode to its commanded correction (a callable of a record, (m, 6)); ``labels``: the
    points drawn and their labels (default every point, by name)."""
    labels = {name: name for name in records} if labels is None else labels
    fig, ax = plt.subplots(figsize=(9.5, 4.5))
    drawn = [np.linalg.norm(sag[1][:, :3], axis=1) * 1e3]
    ax.plot(sag[0] * 1e3, drawn[0], color="k", lw=2, label="static sag (model)")
    styles = {"none": "--", "static": "-", "dynamic": "-."}
    for k, (name, recs) in enumerate((n, r) for n, r in records.items() if n in labels):
        for mode, rec in recs.items():
            e = np.linalg.norm((rec.torch_total - corrections[mode](rec))[:, :3], axis=1) * 1e3
            moving = rec.t <= rec.duration + 1e-9
            drawn.append(np.maximum(e[moving], 1e-6))
            ax.plot(rec.s[moving] * 1e3, drawn[-1], ls=styles.get(mode, ":"), color=f"C{k}",
                    label=f"{labels[name]}, compensation {mode}")
    values = np.concatenate(drawn)
    if values.max() >= 10 * values.min():
        ax.set_yscale("log")
    ax.set_xlabel("arc length along the seam (mm)"); ax.set_ylabel("|torch position error| (mm)")
    ax.set_title("torch path error along the seam (during the motion)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    return save(fig, path)


def write_path_error(result: dict, records: dict, corrections: dict, sag: tuple[np.ndarray, np.ndarray],
                     out_dir: str | Path) -> Path:
    """path_error.json and path_error.png of :func:`weld_robot.studies.on_seam.torch_on_seam`'s
    result; ``sag``: the structure tables' arc lengths (k,) m and static sag (k, 6)."""
    out_dir = Path(out_dir)
    path = write_json(result, out_dir / "path_error.json")
    plot_path_error(records, sag, out_dir / "path_error.png", corrections, same_points(result["points"]))
    return path
