"""Track the weld path with the synchronous controller and the plant: paper Sec 4.1-4.2,
Fig 12-15 (tracking.json, torch_pose.png, joints.png).

`weld-robot track` is the same command.
"""
from weld_robot.cli.commands.track import main


if __name__ == "__main__":
    raise SystemExit(main())
