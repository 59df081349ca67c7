"""Graphviz renderings of the candidate diagrams (``.dot`` always, ``.svg`` where ``dot`` exists)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from weld_robot.candidate import CandidateEvaluator


def write_graph(dot_text: str, stem: Path) -> list[Path]:
    stem.parent.mkdir(parents=True, exist_ok=True)
    dot_path = stem.with_suffix(".dot")
    tmp = dot_path.with_name(dot_path.name + ".tmp")
    tmp.write_text(dot_text)
    tmp.replace(dot_path)
    out = [dot_path]
    dot = shutil.which("dot")
    if dot:
        svg = stem.with_suffix(".svg")
        subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(svg)], check=True)
        out.append(svg)
    return out


def render_candidate_diagrams(ev: CandidateEvaluator, out_dir: str | Path) -> list[Path]:
    """The fast and the reference candidate diagrams, and the reference's tracking subsystems."""
    out_dir = Path(out_dir)
    law = ev.law("double_s", 0.035, 0.036, 0.016)
    written = []
    for reference, name in ((False, "candidate"), (True, "candidate_reference")):
        d = ev.diagram(law, reference=reference).diagram
        written += write_graph(d.GetGraphvizString(max_depth=1), out_dir / name)
        if reference:
            for sub in d.GetSystems():
                if sub.get_name() in ("plant", "synchronous_controller", "inverse_dynamics_controller"):
                    written += write_graph(sub.GetGraphvizString(max_depth=1), out_dir / f"{name}_{sub.get_name()}")
    return written
