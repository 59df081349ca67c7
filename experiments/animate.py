"""The Meshcat replay of a candidate (README's weld_replay.png): weld.html and scheme_vs_quintic.png.

`weld-robot animate` is the same command.
"""
from weld_robot.cli.commands.animate import main


if __name__ == "__main__":
    raise SystemExit(main())
