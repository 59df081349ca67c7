"""Modal validation's files (paper Sec 3.6): modal.json, mode_shapes.png, hammer_frf.png and
frequencies_along_path.png."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.flex.modal import VISIBLE
from weld_robot.flex.model import FlexModel
from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save


def plot_mode_shapes(model: FlexModel, q: np.ndarray, phi: np.ndarray, freqs: np.ndarray,
                     modes: list[int], path: str | Path, pose: str) -> Path:
    """Mode shapes over the arm: side (x-z) and top (x-y) views."""
    pos = model.node_positions(q)
    names = list(model.nodes)
    P = np.array([pos[n] for n in names])
    edges = [(a, b) for _, a, b in model.elements]
    joints = [(j.parent, j.child) for j in model.joints if j.parent]
    fig, axs = plt.subplots(2, len(modes), figsize=(4.4 * len(modes), 7.5), squeeze=False)
    span = np.ptp(P, axis=0).max()
    for col, m in enumerate(modes):
        d = np.array([phi[model.node_index[n]:model.node_index[n] + 3, m] for n in names])
        D = P + d * (0.15 * span / np.abs(d).max())
        for row, (i, j, lab) in enumerate(((0, 2, "z"), (0, 1, "y"))):
            ax = axs[row, col]
            for A, B in edges + joints:
                ia, ib = names.index(A), names.index(B)
                ax.plot(P[[ia, ib], i], P[[ia, ib], j], color="0.7", lw=2)
                ax.plot(D[[ia, ib], i], D[[ia, ib], j], color="tab:red", lw=2)
            ax.set_aspect("equal"); ax.grid(alpha=0.3)
            ax.set_xlabel("x (m)"); ax.set_ylabel(f"{lab} (m)")
            ax.set_title(f"mode {m + 1}: {freqs[m]:.2f} Hz ({'side' if row == 0 else 'top'} view)")
    fig.suptitle(f"mode shapes seen at the torch, {pose} (grey: undeformed)")
    fig.tight_layout()
    return save(fig, path)


def write_modal(result: dict, extra: dict, model: FlexModel, out_dir: str | Path) -> Path:
    """modal.json and the figures of :func:`weld_robot.studies.modal.modal_validation`'s result
    (``extra``: the pose, the mode shapes, the modes shown and the hammer test) on ``model``."""
    out_dir = Path(out_dir)
    count = len(result["modes"])
    q, phi, shown, hammer = extra["q"], extra["phi"], extra["shown"], extra["hammer"]
    f, part = result["frequencies_hz"], result["torch_participation"]
    welding = "paired_modes" in result
    path = write_json(result, out_dir / "modal.json")
    pose = "q = [0, 90, 0, 0, 0, 0] deg" if welding else "the scenario's start"
    plot_mode_shapes(model, q, phi, f, shown, out_dir / "mode_shapes.png", pose)
    s, f_path = result["frequencies_along_path"]["s_m"], result["frequencies_along_path"]["frequencies_hz"]
    fig, ax = plt.subplots(figsize=(9.5, 4))
    for i in range(f_path.shape[1]):
        ax.plot(s * 1e3, f_path[:, i], marker=".", label=f"mode {i + 1}")
    ax.set_xlabel("arc length along the seam (mm)"); ax.set_ylabel("natural frequency (Hz)")
    ax.set_title("natural frequencies along the weld path"); ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    save(fig, out_dir / "frequencies_along_path.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.semilogy(hammer["freq_hz"], hammer["frf_m_per_n"], label="virtual hammer FRF (sum of x, y, z taps)")
    for k, i in enumerate(range(min(count, 8))):
        style = dict(color="tab:red", ls="--") if part[i] >= VISIBLE else dict(color="0.6", ls=":")
        ax.axvline(f[i], lw=0.8, label=("eigenvalue seen at the torch" if k == 0 else None), **style)
    if welding:
        for fe in paper.TABLE4_EXPERIMENT_HZ:
            ax.axvline(fe, color="k", ls=":", lw=0.8)
    ax.set_xlabel("frequency (Hz)"); ax.set_ylabel("|H| (m/N)"); ax.grid(alpha=0.3, which="both")
    ax.set_title("virtual hammer test at the torch (grey dotted: modes not seen there; black: Table 4)")
    ax.legend(fontsize=8)
    save(fig, out_dir / "hammer_frf.png")
    return path
