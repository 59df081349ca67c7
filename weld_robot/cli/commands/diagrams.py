"""Graphviz of the candidate diagram (fast and reference) and of their subsystems.

Writes OUT/<name>.dot always and OUT/<name>.svg where Graphviz's `dot` is installed.
"""
from __future__ import annotations

import shutil
import sys

from weld_robot.cli.args import OneLineParser, add_out_argument, check_before_work


def main(argv: list[str] | None = None, prog: str = "render_diagrams") -> int:
    """Render the diagrams and print the files written; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_out_argument(ap, "diagrams")
    args = ap.parse_args(argv)
    check_before_work(ap, args)
    from weld_robot.evaluation.plan import make_plan
    from weld_robot.reports.graphviz import write_graphs
    from weld_robot.studies.diagrams import diagram_graphs
    for p in write_graphs(diagram_graphs(make_plan()), args.out):
        print(p)
    if shutil.which("dot") is None:
        print("note: Graphviz's dot is not installed, so only the .dot files were written (Debian: apt install "
              "graphviz; then run this again for the .svg)", file=sys.stderr)
    return 0
