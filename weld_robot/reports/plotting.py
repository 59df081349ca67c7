"""Matplotlib figures shared by the experiments (no Drake systems here)."""
from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from weld_robot.atomic import write_atomic  # noqa: E402

# (from, to, label) segments of the arm drawn from model_report.arm_points(); passive links dashed
ARM_SEGMENTS = [("S", "E", "rear arm"), ("F", "W4", "rotating arm"), ("W4", "W5", "forearm"),
                ("W5", "W6", "wrist"), ("W6", "tip", "torch")]
PASSIVE_SEGMENTS = [("O_L", "G", "left crank"), ("G", "F_L", "pull rod"),
                    ("P_R", "N", "right crank"), ("N", "M_R", "auxiliary rod")]


def draw_arm(ax, points: dict[str, np.ndarray], colour: str, label: str) -> None:
    """Draw the arm on a 3D axis from named points (m)."""
    ax.plot(*np.c_[[0, 0, 0], [0, 0, points["S"][2]], points["S"]], color="0.4", lw=4)  # waist
    for a, b, _ in ARM_SEGMENTS:
        ax.plot(*np.c_[points[a], points[b]], color=colour, lw=3)
    for a, b, _ in PASSIVE_SEGMENTS:
        ax.plot(*np.c_[points[a], points[b]], color=colour, lw=1.5, ls="--")
    ax.scatter(*points["tip"], color=colour, s=30, label=label)


def set_equal_3d(ax, pts: np.ndarray) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2 + 0.05
    ax.set_xlim(c[0] - r, c[0] + r); ax.set_ylim(c[1] - r, c[1] + r); ax.set_zlim(max(0, c[2] - r), c[2] + r)
    ax.set_xlabel("x (m)"); ax.set_ylabel("y (m)"); ax.set_zlabel("z (m)")


def save(fig, path: str | Path) -> Path:
    """Save a figure (format from the suffix) through the atomic writer, and close it."""
    path = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", dpi=130, bbox_inches="tight")
    plt.close(fig)
    return write_atomic(path, buf.getvalue())


def plot_arm_poses(named_points: list[tuple[str, dict[str, np.ndarray]]], path: str | Path,
                   arc: np.ndarray | None = None, title: str = "") -> Path:
    """The arm at several configurations (3D view and side view), optionally with an arc (N, 3)."""
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    allp = []
    for (label, pts), c in zip(named_points, colours):
        draw_arm(ax, pts, c, label)
        for a, b, _ in ARM_SEGMENTS:
            ax2.plot([pts[a][0], pts[b][0]], [pts[a][2], pts[b][2]], color=c, lw=3)
        for a, b, _ in PASSIVE_SEGMENTS:
            ax2.plot([pts[a][0], pts[b][0]], [pts[a][2], pts[b][2]], color=c, lw=1.5, ls="--")
        ax2.plot([0, 0, pts["S"][0]], [0, pts["S"][2], pts["S"][2]], color="0.4", lw=4)
        ax2.scatter(pts["tip"][0], pts["tip"][2], color=c, s=30, label=label, zorder=3)
        allp += list(pts.values())
    if arc is not None:
        ax.plot(*arc.T, color="k", lw=1.5, label="weld arc")
        ax2.plot(arc[:, 0], arc[:, 2], color="k", lw=1.5, label="weld arc")
        allp += list(arc)
    set_equal_3d(ax, np.array(allp + [np.zeros(3)]))
    ax.view_init(elev=20, azim=-60)
    ax2.set_aspect("equal"); ax2.grid(alpha=0.3)
    ax2.set_xlabel("x (m)"); ax2.set_ylabel("z (m)"); ax2.set_title("side view (x-z; dashed: parallelograms)")
    ax2.legend(loc="upper left", fontsize=8)
    fig.suptitle(title)
    return save(fig, path)


def plot_torch_motion(t: np.ndarray, p: np.ndarray, euler: np.ndarray, path: str | Path,
                      title: str = "") -> Path:
    """Fig 12 style: torch position (m) and Euler angles alpha, beta, gamma (deg) against time."""
    fig, axs = plt.subplots(2, 3, figsize=(12, 5.5), sharex=True)
    for i, name in enumerate("xyz"):
        axs[0, i].plot(t, p[:, i]); axs[0, i].set_ylabel(f"{name} (m)")
    for i, name in enumerate(("alpha", "beta", "gamma")):
        axs[1, i].plot(t, np.degrees(euler[:, i])); axs[1, i].set_ylabel(f"{name} (deg)")
        axs[1, i].set_xlabel("t (s)")
    for ax in axs.flat:
        ax.grid(alpha=0.3)
    fig.suptitle(title or "torch position and attitude (Fig 12 style)")
    fig.tight_layout()
    return save(fig, path)


def plot_joint_curves(t: np.ndarray, curves: dict[str, np.ndarray], path: str | Path,
                      title: str = "") -> Path:
    """Fig 13-16 style: one panel per quantity, six joints each; ``curves`` maps a y label to (N, 6)."""
    fig, axs = plt.subplots(len(curves), 1, figsize=(9, 2.6 * len(curves)), sharex=True, squeeze=False)
    for ax, (label, y) in zip(axs[:, 0], curves.items()):
        for j in range(y.shape[1]):
            ax.plot(t, y[:, j], label=f"joint {j + 1}")
        ax.set_ylabel(label); ax.grid(alpha=0.3)
    axs[0, 0].legend(ncol=6, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 1.35))
    axs[-1, 0].set_xlabel("t (s)")
    fig.suptitle(title, y=1.02)
    fig.tight_layout()
    return save(fig, path)
