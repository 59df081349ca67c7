"""A scenario's weld program: the timeline, the settle before every arc, the air moves against
Ruckig's, program.json, program.png and trajectory.csv (with --optimize, NSGA-II over the air
moves).

`weld-robot program` is the same command.
"""
from weld_robot.cli.commands.program import main


if __name__ == "__main__":
    raise SystemExit(main())
