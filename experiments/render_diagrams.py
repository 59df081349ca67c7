"""Graphviz of the candidate diagram (fast and reference) and of their subsystems.

Writes OUT/<name>.dot always and OUT/<name>.svg where Graphviz's `dot` is installed.
"""
from __future__ import annotations

from pathlib import Path

from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.cli.args import OneLineParser
from weld_robot.reports.graphviz import render_candidate_diagrams


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="render_diagrams", description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("diagrams"))
    args = ap.parse_args(argv)
    written = render_candidate_diagrams(CandidateEvaluator(), args.out)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
