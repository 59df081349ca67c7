"""Graphviz of the candidate diagrams (diagrams/*.dot, *.svg).

`weld-robot diagrams` is the same command.
"""
from weld_robot.cli.commands.diagrams import main


if __name__ == "__main__":
    raise SystemExit(main())
