"""Dual-S scheme B against a quintic of the same duration: paper Sec 5.2, Fig 18
(compare.json, fig18_compare.png).

`weld-robot quintic` is the same command.
"""
from weld_robot.cli.commands.quintic import main


if __name__ == "__main__":
    raise SystemExit(main())
