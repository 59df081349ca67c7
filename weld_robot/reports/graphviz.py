"""Graphviz renderings of the candidate diagrams (``.dot`` always, ``.svg`` where ``dot`` exists)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from weld_robot.atomic import write_atomic


def write_graph(dot_text: str, stem: Path) -> list[Path]:
    """``stem``.dot, and ``stem``.svg when Graphviz's ``dot`` is installed."""
    out = [write_atomic(stem.with_suffix(".dot"), dot_text)]
    dot = shutil.which("dot")
    if dot:
        svg = subprocess.run([dot, "-Tsvg"], input=dot_text.encode(), check=True, capture_output=True).stdout
        out.append(write_atomic(stem.with_suffix(".svg"), svg))
    return out


def write_graphs(graphs: dict[str, str], out_dir: str | Path) -> list[Path]:
    """Each named Graphviz text as ``out_dir/NAME.dot`` (and ``.svg``)."""
    out_dir = Path(out_dir)
    return [p for name, text in graphs.items() for p in write_graph(text, out_dir / name)]
