"""The main job: reproduce the paper end to end (Tables 4 and 6, Fig 11-18) and write
results/paper/summary.md.

`weld-robot reproduce` is the same command.
"""
from weld_robot.cli.commands.reproduce import main


if __name__ == "__main__":
    raise SystemExit(main())
