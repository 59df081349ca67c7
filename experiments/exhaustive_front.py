"""The exhaustive grid front that Fig 11's NSGA-II run is held to: grid.csv, front.csv,
frame.json, grid.json, front.png.

`weld-robot grid` is the same command.
"""
from weld_robot.cli.commands.grid import main


if __name__ == "__main__":
    raise SystemExit(main())
