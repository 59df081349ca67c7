"""Graphviz renderings of the candidate diagrams (``.dot`` always, ``.svg`` where ``dot`` exists)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from weld_robot.atomic import write_atomic
from weld_robot.evaluation.evaluator import CandidateEvaluator


def write_graph(dot_text: str, stem: Path) -> list[Path]:
    """``stem``.dot, and ``stem``.svg when Graphviz's ``dot`` is installed."""
    out = [write_atomic(stem.with_suffix(".dot"), dot_text)]
    dot = shutil.which("dot")
    if dot:
        svg = subprocess.run([dot, "-Tsvg"], input=dot_text.encode(), check=True, capture_output=True).stdout
        out.append(write_atomic(stem.with_suffix(".svg"), svg))
    return out


def render_candidate_diagrams(ev: CandidateEvaluator, out_dir: str | Path) -> list[Path]:
    """The fast and the reference candidate diagrams, and the reference's tracking subsystems."""
    out_dir = Path(out_dir)
    law = ev.law("double_s", 0.035, 0.036, 0.016)
    written = write_graph(ev.fast_diagram([law]).diagram.GetGraphvizString(max_depth=1), out_dir / "candidate")
    d = ev.reference_diagram(law).diagram
    written += write_graph(d.GetGraphvizString(max_depth=1), out_dir / "candidate_reference")
    for sub in d.GetSystems():
        if sub.get_name() in ("plant", "synchronous_controller", "inverse_dynamics_controller"):
            written += write_graph(sub.GetGraphvizString(max_depth=1), out_dir / f"candidate_reference_{sub.get_name()}")
    return written
