"""Identify the modes of a tap test at the torch: modes.json and psd.png from a CSV
recording t,ax,ay,az.

`weld-robot identify` is the same command.
"""
from weld_robot.cli.commands.identify import main


if __name__ == "__main__":
    raise SystemExit(main())
