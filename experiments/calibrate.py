"""Calibrate a scenario's flexible structure to its measurements: calibration.json,
structure.yaml and calibrated_scenario.yaml.

`weld-robot calibrate` is the same command.
"""
from weld_robot.cli.commands.calibrate import main


if __name__ == "__main__":
    raise SystemExit(main())
