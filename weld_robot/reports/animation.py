"""The Meshcat replay as standalone HTML (plays offline; recorded by
:func:`weld_robot.studies.replay.record_weld`), and the side-by-side figure of several laws."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from weld_robot.atomic import write_atomic
from weld_robot.reports.plotting import plt, save


def write_replay(meshcat, out_html: str | Path, title: str) -> Path:
    """The recorded scene of ``meshcat`` as standalone HTML, titled ``title``."""
    html = meshcat.StaticHtml()
    html = re.sub(r"<title>.*?</title>", f"<title>{title}</title>", html, count=1, flags=re.S)
    if "<title>" not in html:
        html = html.replace("<head>", f"<head><title>{title}</title>", 1)
    return write_atomic(out_html, html)


def plot_side_by_side(laws: dict, records: list, path: str | Path) -> Path:
    """|motion-induced torch displacement| over time of several laws (and their records), on the
    same axes."""
    fig, axs = plt.subplots(1, len(laws), figsize=(6 * len(laws), 3.8), sharey=True, squeeze=False)
    for ax, (name, law), rec in zip(axs[0], laws.items(), records):
        ax.plot(rec.t, np.linalg.norm(rec.torch_vibration[:, :3], axis=1) * 1e6)
        ax.axvline(law.duration, color="0.5", ls=":")
        ax.set_title(f"{name} (T = {law.duration:.2f} s)"); ax.set_xlabel("t (s)"); ax.grid(alpha=0.3)
    axs[0, 0].set_ylabel("|torch elastic displacement| (µm)")
    fig.suptitle("motion-induced torch displacement, same axes (dotted: stop)")
    fig.tight_layout()
    return save(fig, path)
