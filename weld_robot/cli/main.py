"""`weld-robot COMMAND [options]`: the experiments as one command (pyproject's [project.scripts]).

Each command is a module of weld_robot.cli.commands whose ``main(argv, prog)`` the experiment
script of the same job (experiments/*.py) also calls; `weld-robot COMMAND --help` lists its
options with their defaults and units.
"""
from __future__ import annotations

import importlib
import sys

# command -> (module in weld_robot.cli.commands, the experiment script, what it does)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "pose": ("pose", "-", "the torch pose at q_start and the joints' headroom: where to write a seam"),
    "simulate": ("simulate", "simulate_candidate.py", "simulate one candidate timing (Fig 13-17)"),
    "optimize": ("optimize", "optimize_trajectory.py", "NSGA-II over the timing's limits (Fig 11, Table 6)"),
    "export": ("export", "export_plan.py", "export a plan for a controller (refuses an infeasible one)"),
    "program": ("program", "weld_program.py", "a weld program: air moves, settle, welds at travel speed, retract"),
    "check": ("check", "-", "check an exported plan on a model or against a measured torch path"),
    "grid": ("grid", "exhaustive_front.py", "the exhaustive grid front the optimisation is held to"),
    "compare": ("compare", "compare_laws.py", "which family of timing laws wins (beyond the paper)"),
    "quintic": ("quintic", "compare_quintic.py", "dual-S scheme B against a quintic (Fig 18)"),
    "jerk": ("jerk", "jerk_limited.py", "the fastest jerk-limited timing against the dual-S and the bound"),
    "track": ("track", "track_arc.py", "track the weld path with the controller and plant (Fig 12-15)"),
    "modes": ("modes", "modal_validation.py", "modal validation (Table 4)"),
    "identify": ("identify", "identify_modes.py", "the modes of a tap-test recording (modes.json, psd.png)"),
    "calibrate": ("calibrate", "calibrate.py", "calibrate the structure to measurements"),
    "animate": ("animate", "animate.py", "a Meshcat replay of a candidate"),
    "diagrams": ("diagrams", "render_diagrams.py", "Graphviz of the candidate diagrams"),
    "reproduce": ("reproduce", "reproduce_paper.py", "reproduce the paper end to end (summary.md)"),
}
PROG = "weld-robot"
INTERRUPTED = 130            # the exit status of a command ended by Ctrl-C (128 + SIGINT)


def usage() -> str:
    """The top-level help: every command with what it does and its experiment script."""
    width = max(map(len, COMMANDS))
    rows = [f"  {name:{width}s}  {what}" + ("" if script == "-" else f" [experiments/{script}]")
            for name, (_, script, what) in COMMANDS.items()]
    return (f"usage: {PROG} COMMAND [options]   ({PROG} COMMAND --help: its options, defaults and units)\n\n"
            "commands:\n" + "\n".join(rows))


def main(argv: list[str] | None = None) -> int:
    """Run ``weld-robot COMMAND ...``; the exit status (2 with one line for an unknown command)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0 if argv else 2
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        print(f"{PROG}: {name!r} is not a command; choose one of {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    try:
        module = importlib.import_module(f"weld_robot.cli.commands.{COMMANDS[name][0]}")
        return module.main(rest, prog=f"{PROG} {name}")
    except KeyboardInterrupt:
        print(f"{PROG} {name}: interrupted; files are written whole or not at all (an optimisation resumes from "
              "its last generation's checkpoint when run again on the same --out)", file=sys.stderr)
        return INTERRUPTED


if __name__ == "__main__":
    raise SystemExit(main())
