"""Modal validation: paper Sec 3.6, Table 4 (modal.json, mode_shapes.png,
frequencies_along_path.png, hammer_frf.png).

`weld-robot modes` is the same command.
"""
from weld_robot.cli.commands.modes import main


if __name__ == "__main__":
    raise SystemExit(main())
