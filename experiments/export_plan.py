"""Export a chosen plan for a controller: trajectory.csv, torch.csv and plan.json (an infeasible
plan only with --allow-infeasible).

`weld-robot export` is the same command.
"""
from weld_robot.cli.commands.export import main


if __name__ == "__main__":
    raise SystemExit(main())
