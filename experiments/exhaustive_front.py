"""The exhaustive grid front that Fig 11's NSGA-II run is held to: grid.csv, front.csv,
frame.json, grid.json, front.png.

`weld-robot grid` is the same command.
"""
from weld_robot.cli.commands.grid import main

raise SystemExit(main())
