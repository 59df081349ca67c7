"""NSGA-II over the dual-S timing's limits: paper Sec 4.5, 5.1-5.2, Fig 11 and Table 6
(pareto.csv, schemes.json, fig11_pareto.png, ...).

`weld-robot optimize` is the same command.
"""
from weld_robot.cli.commands.optimize import main


if __name__ == "__main__":
    raise SystemExit(main())
