"""Command-line helpers shared by the `weld-robot` commands (and so the experiment scripts)."""
from __future__ import annotations

import argparse
import os
import socket
import sys
from pathlib import Path

import numpy as np


class HelpFormatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The description as written; every option's default after its help (whose text gives the
    unit).  Defaults of None or False (the help says what happens then) are not repeated."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "%(default)" in text or action.default in (None, False, argparse.SUPPRESS) or action.required:
            return text
        if action.option_strings or action.nargs in (argparse.OPTIONAL, argparse.ZERO_OR_MORE):
            return text + " (default: %(default)s)"
        return text


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports bad input as one line naming the value, exit status 2; --help shows
    every default (:class:`HelpFormatter`)."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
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
    ap.add_argument("--pop", type=positive_int, default=pop, help="population size, candidates")
    ap.add_argument("--gen", type=positive_int, default=gen, help="generations")
    ap.add_argument("--seed", type=int, default=1, help="random seed")
    add_workers_argument(ap)


def add_workers_argument(ap) -> None:
    """--workers N: local worker processes (default 2)."""
    ap.add_argument("--workers", type=positive_int, default=2, help="local worker processes")


def add_scheduler_argument(ap) -> None:
    """--scheduler ADDRESS: a Dask scheduler instead of the local pool (checked by check_scheduler)."""
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="a Dask scheduler, tcp://host:port (default: the local process pool)")


def add_out_argument(ap, default: str | None) -> None:
    """--out FOLDER (required when ``default`` is None)."""
    if default is None:
        ap.add_argument("--out", type=Path, required=True, metavar="FOLDER", help="output folder")
    else:
        ap.add_argument("--out", type=Path, default=Path(default), metavar="FOLDER", help="output folder")


def add_law_argument(ap) -> None:
    """--law NAME: a family of timing laws (checked by :func:`check_law`)."""
    from weld_robot.trajectory.families import LAWS
    ap.add_argument("--law", default="double_s", help=f"the family of timing laws: one of {', '.join(LAWS)}")


def check_law(ap, law: str) -> None:
    """ap.error unless ``law`` is a family of weld_robot.trajectory.families."""
    from weld_robot.trajectory.families import LAWS
    if law not in LAWS:
        ap.error(f"argument --law: {law!r} does not exist; choose one of {', '.join(LAWS)}")


def check_out(out: str | Path) -> None:
    """ValueError in one line unless ``out`` is a folder this process can write or create
    (nothing is created: the nearest existing ancestor must be a writable folder)."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: is an existing file, not a folder; give a folder to write into")
    probe = out
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise ValueError(f"--out {out}: {probe} is a file, so no folder can be made under it")
    if not _writable(probe):
        where = "" if probe == out else f" ({probe} is where it would be made)"
        raise ValueError(f"--out {out}: the folder {probe} is not writable{where}; give a writable folder")


def _writable(folder: Path) -> bool:
    """Whether a file can be made in ``folder``: os.access, then a probe file (root ignores
    permission bits, not a read-only file system)."""
    if not os.access(folder, os.W_OK | os.X_OK):
        return False
    import tempfile
    try:
        fd, tmp = tempfile.mkstemp(prefix=".weld_robot_probe.", dir=folder)
    except OSError:
        return False
    os.close(fd)
    os.unlink(tmp)
    return True


def check_scheduler(address: str | None, timeout: float = 2.0) -> None:
    """ValueError in one line unless a TCP connection to the Dask scheduler at ``address``
    (tcp://host:port or host:port) opens within ``timeout`` s; None (the local pool) passes."""
    if address is None:
        return
    hostport = address.split("://", 1)[-1].rstrip("/")
    host, sep, port = hostport.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise ValueError(f"--scheduler {address}: give tcp://host:port, e.g. tcp://127.0.0.1:8786")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as err:
        reason = err.strerror or type(err).__name__.lower()
        raise ValueError(f"--scheduler {address}: no Dask scheduler answers there within {timeout:g} s "
                         f"({reason}); start one (dask scheduler) or leave --scheduler out for the "
                         "local pool") from None


def check_before_work(ap, args) -> None:
    """Every check of the common arguments (--out, --scheduler) before any work: ap.error in one
    line, exit status 2, nothing created."""
    try:
        if getattr(args, "out", None) is not None:
            check_out(args.out)
        check_scheduler(getattr(args, "scheduler", None))
    except ValueError as err:
        ap.error(str(err))


def add_scheme_arguments(ap) -> None:
    """--scheme A|B|C, --schemes FILE and --vmax/--amax/--jmax: a plan given as a scheme of an
    optimisation or by its limits along the seam (a schemes.json read by :func:`read_scheme`)."""
    ap.add_argument("--scheme", choices=["A", "B", "C"], default=None,
                    help="A least time, B least vibration, C least energy (or give --vmax, --amax, --jmax)")
    ap.add_argument("--schemes", type=Path, default=None, metavar="FILE",
                    help="an optimisation's schemes.json (default: Table 6 for the paper's tasks)")
    for name, what in (("vmax", "v_max along the seam, m/s"), ("amax", "a_max along the seam, m/s^2"),
                       ("jmax", "j_max along the seam, m/s^3")):
        ap.add_argument(f"--{name}", type=positive_float, default=None, help=f"{what} (instead of --scheme)")


LIMITS = ("v_max", "a_max", "j_max")          # the limits along the seam the flags give
_KEYS = {"v_max": "v_max_m_s", "a_max": "a_max_m_s2", "j_max": "j_max_m_s3"}


def law_limits(law: str) -> tuple[str, ...]:
    """The limits along the seam a law family takes (all three but for the families of j_max
    alone, timed under Eq 58)."""
    from weld_robot.trajectory.families import family
    own = tuple(v for v in family(law).variables if v in LIMITS)
    return own or LIMITS


def read_scheme(ap, schemes: Path, name: str, need=LIMITS, scenario=None
                ) -> tuple[float | None, float | None, float | None]:
    """(v_max, a_max, j_max) of scheme ``name`` in an optimisation's schemes.json, None for a
    limit the scheme does not give (ap.error in one line for a missing or malformed file, a
    scheme without one of ``need``, or, given the ``scenario`` file, the schemes of another
    scenario: schemes.json records the file and the sha256 of the one it was optimised on)."""
    import json
    if not schemes.is_file():
        ap.error(f"argument --schemes: {schemes} does not exist")
    keys = " and ".join(_KEYS[v] for v in need)
    try:
        s = json.loads(schemes.read_text())[name]
        if any(_KEYS[v] not in s for v in need):
            raise KeyError(name)
        limits = tuple(s.get(_KEYS[v]) for v in LIMITS)
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):
        ap.error(f"argument --schemes: {schemes} has no scheme {name} with {keys} "
                 "(an optimisation's schemes.json is expected)")
    recorded = s.get("scenario") if isinstance(s, dict) else None
    if scenario is not None and recorded:
        from weld_robot.scenario import load_scenario
        from weld_robot.studies.schemes import scenario_identity
        try:
            mine = scenario_identity(load_scenario(scenario))
        except ValueError as err:
            ap.error(str(err))
        if mine["sha256"] != recorded.get("sha256"):
            ap.error(f"argument --schemes: {schemes} holds the schemes of scenario {recorded.get('file')} "
                     f"(sha256 {str(recorded.get('sha256'))[:12]}...), not of {mine['file']} "
                     f"({mine['sha256'][:12]}...); give the schemes.json of this scenario's optimisation")
    return limits


def add_task_arguments(ap) -> None:
    """--task NAME | --scenario FILE: which weld task (default: the paper's, reconstructed)."""
    from weld_robot.scenario import TASKS
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--task", choices=list(TASKS), default=None,
                   help="a task of the paper: reconstructed (our arm's arc from P_0 to P_f) "
                        "or paper-length (the same circle for Table 6's 0.2913 m); default reconstructed")
    g.add_argument("--scenario", default=None, metavar="FILE",
                   help="a scenario file (README.md: the schema); default the --task")
    ap.add_argument("--set", action="append", default=None, metavar="KEY=VALUE",
                    help="override a field of the scenario's tree, e.g. --set limits.torque=[25,12,7.1,16,3,5], "
                         "--set simulation.hold=0.5 or --set fidelity.stepping.samples=16 (repeatable; checked "
                         "like the file; weld_robot/scenario/schema.py lists every field)")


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
    """The scenario the --task / --scenario / --set arguments describe, with the options that set
    its fields (--compensate, --plan-stiffness-scale, --lower, --upper) applied after --set,
    loaded and checked (ValueError in one line naming the file and the field)."""
    from weld_robot.scenario import load_scenario
    overrides = overrides_of(args) | compensation_overrides(args) | bounds_overrides_of(args)
    return load_scenario(scenario_file(args), overrides or None)


def add_compensation_arguments(ap) -> None:
    """--compensate none|static|dynamic and --plan-stiffness-scale K: the scenario's
    ``compensation`` (weld_robot.evaluation.plan.compensated)."""
    ap.add_argument("--compensate", choices=["none", "static", "dynamic"], default=None,
                    help="static: command the seam minus the torch's predicted gravity sag, so that it lands on the "
                         "seam (the motion's own deflection and ringing are left); dynamic: also move the joints "
                         "against the torch's quasi-static deflection under the motion's load, which cancels most "
                         "of the ringing too (default: the scenario's compensation.mode, none unless it says)")
    ap.add_argument("--plan-stiffness-scale", type=positive_float, default=None, metavar="K",
                    help="plan the compensation on the structure's stiffness times K, evaluate on the nominal "
                         "(what a model K times too stiff leaves), dimensionless (default: the scenario's, 1)")


def compensation_overrides(args) -> dict:
    """The scenario overrides the --compensate / --plan-stiffness-scale arguments give."""
    out = {}
    if getattr(args, "compensate", None) is not None:
        out["compensation.mode"] = args.compensate
    if getattr(args, "plan_stiffness_scale", None) is not None:
        out["compensation.plan_stiffness_scale"] = args.plan_stiffness_scale
    return out


def add_bounds_arguments(ap) -> None:
    """--lower V A J / --upper V A J: the optimisation's bounds (the scenario's ``bounds``)."""
    for side in ("lower", "upper"):
        ap.add_argument(f"--{side}", type=positive_float, nargs=3, default=None, metavar=("V", "A", "J"),
                        help=f"{side} bounds of v_max m/s, a_max m/s^2, j_max m/s^3; default the scenario's")


def bounds_overrides_of(args) -> dict:
    """The scenario overrides the --lower / --upper arguments give."""
    return {f"bounds.{side}": list(getattr(args, side)) for side in ("lower", "upper")
            if getattr(args, side, None) is not None}
