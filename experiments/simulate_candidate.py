"""Simulate one candidate timing of the weld arc: paper Sec 4.3-4.4, Fig 13-17
(candidate.json, joints.png, torch_vibration.png).

`weld-robot simulate` is the same command.
"""
from weld_robot.cli.commands.simulate import main


if __name__ == "__main__":
    raise SystemExit(main())
