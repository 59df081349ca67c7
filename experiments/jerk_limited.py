"""The fastest jerk-limited timing of the seam against the dual-S and the bound, beyond the paper:
jerk_limited.json and jerk_limited.png.

`weld-robot jerk` is the same command.
"""
from weld_robot.cli.commands.jerk import main


if __name__ == "__main__":
    raise SystemExit(main())
