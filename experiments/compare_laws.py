"""Which family of timing laws wins, beyond the paper: laws.json and laws.png.

`weld-robot compare` is the same command.
"""
from weld_robot.cli.commands.compare import main


if __name__ == "__main__":
    raise SystemExit(main())
