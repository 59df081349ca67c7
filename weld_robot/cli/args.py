"""Command-line helpers shared by the experiment scripts."""
from __future__ import annotations

import argparse
import sys

import numpy as np


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports bad input as one line naming the value, exit status 2."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # noqa: D102
        print(f"{self.prog}: {message}", file=sys.stderr)
        raise SystemExit(2)


def positive_float(text: str) -> float:
    """An argparse type: a finite number > 0."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (np.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"{text} must be a finite number > 0")
    return v


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{v} must be >= 1")
    return v


def fail(prog: str, err: Exception) -> int:
    """Report an error as one line on stderr; the exit status."""
    print(f"{prog}: {err}", file=sys.stderr)
    return 2


def add_run_arguments(ap, pop: int = 50, gen: int = 50) -> None:
    """--pop, --gen, --seed, --workers: the NSGA-II run (default the paper's 50 x 50, seed 1, 2 workers)."""
    ap.add_argument("--pop", type=positive_int, default=pop, help=f"population size (default {pop})")
    ap.add_argument("--gen", type=positive_int, default=gen, help=f"generations (default {gen})")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    ap.add_argument("--workers", type=positive_int, default=2, help="worker processes (default 2)")


def add_task_arguments(ap) -> None:
    """--task NAME | --scenario FILE: which weld task (default: the paper's, reconstructed)."""
    from weld_robot.scenario import TASKS
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--task", choices=list(TASKS), default=None,
                   help="a task of the paper: reconstructed (default; our arm's arc from P_0 to P_f) "
                        "or paper-length (the same circle for Table 6's 0.2913 m)")
    g.add_argument("--scenario", default=None, help="a scenario file (README.md: the schema)")
    ap.add_argument("--set", action="append", default=None, metavar="KEY=VALUE",
                    help="override a field of the scenario, e.g. --set limits.torque=[25,12,7.1,16,3,5] "
                         "(repeatable; checked like the file)")


def scenario_file(args):
    """The scenario file the --task / --scenario arguments name."""
    from weld_robot.scenario import scenario_for
    return scenario_for(args.task, args.scenario)


def overrides_of(args) -> dict:
    """The --set KEY=VALUE arguments as scenario overrides (VALUE read as YAML: a number, a list
    [1, 2, 3], a string); ValueError naming a malformed one."""
    import yaml
    out = {}
    for item in getattr(args, "set", None) or []:
        key, eq, value = item.partition("=")
        if not eq or not key.strip():
            raise ValueError(f"--set {item!r}: give KEY=VALUE, e.g. --set limits.torque=[25,12,7.1,16,3,5]")
        try:
            out[key.strip()] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise ValueError(f"--set {item!r}: {value!r} is not a YAML value") from None
    return out


def scenario_of(args):
    """The scenario the --task / --scenario / --set arguments describe, loaded and checked
    (ValueError in one line naming the file and the field)."""
    from weld_robot.scenario import load_scenario
    return load_scenario(scenario_file(args), overrides_of(args) or None)


def add_bounds_arguments(ap) -> None:
    """--lower V A J / --upper V A J: the optimisation's bounds (default the scenario's)."""
    for side in ("lower", "upper"):
        ap.add_argument(f"--{side}", type=positive_float, nargs=3, default=None, metavar=("V", "A", "J"),
                        help=f"{side} bounds of v_max (m/s), a_max (m/s^2), j_max (m/s^3); default the scenario's")


def bounds_of(args) -> dict:
    """prepare_problem keyword arguments for the --lower / --upper arguments."""
    return {side: None if getattr(args, side) is None else tuple(getattr(args, side))
            for side in ("lower", "upper")}
