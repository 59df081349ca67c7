"""Loading a scenario: the file, the overrides (``--set KEY=VALUE``) applied to it, the checks."""
from __future__ import annotations

import dataclasses as dc
import json
from pathlib import Path

from weld_robot import MODELS_DIR
from weld_robot.scenario.schema import Scenario, file_label
from weld_robot.scenario.validate import validate
from weld_robot.typed_yaml import blamed, load_typed, rebuild

PAPER_TASK = MODELS_DIR / "paper_task.yaml"
PAPER_LENGTH_TASK = MODELS_DIR / "paper_length_task.yaml"
TABLE4_MEASUREMENTS = MODELS_DIR / "table4_measurements.yaml"   # the paper's task with Table 4 as measurements
PAPER_PROGRAM = MODELS_DIR / "paper_program.yaml"               # a weld program of three welds on the paper's robot
TASKS = {"reconstructed": PAPER_TASK, "paper-length": PAPER_LENGTH_TASK}


def load_scenario(path: str | Path = PAPER_TASK, overrides: dict | None = None) -> Scenario:
    """Load and check a scenario file (:mod:`weld_robot.scenario.schema`).  ``overrides``: dotted
    fields of the tree set before the check, e.g. ``{"limits.torque": [...], "simulation.hold":
    0.5, "compensation.mode": "static"}`` (the one way to change a scenario without a new file;
    they count in its digest).

    Raises:
        ValueError: one line, ``"<file>: <field> ..."``, naming what is wrong.
    """
    path = Path(path)
    s = load_typed(Scenario, Path(file_label(path)), what="scenario file", overrides=overrides)   # named as messages name it
    s = dc.replace(s, source=str(path.resolve()),
                   overrides=json.dumps(overrides, sort_keys=True) if overrides else "")
    try:
        return validate(s)
    except ValueError as err:
        raise ValueError(f"{blamed(file_label(path), str(err), overrides)}: {err}") from None


def applied_overrides(s: Scenario) -> dict:
    """The overrides a loaded scenario was given (empty: none)."""
    return json.loads(s.overrides) if s.overrides else {}


def with_overrides(s: Scenario, overrides: dict) -> Scenario:
    """The scenario ``s`` with more overrides: a new tree, checked like a file, its ``overrides``
    recording them with the earlier ones (an override given again replaces the earlier one).

    Raises:
        ValueError: one line, ``"<file>: <field> ..."``, naming what is wrong.
    """
    if not overrides:
        return s
    try:
        out = rebuild(s, overrides)
        out = dc.replace(out, source=s.source, overrides=json.dumps(applied_overrides(s) | dict(overrides),
                                                                    sort_keys=True))
        return validate(out)
    except ValueError as err:
        raise ValueError(f"{blamed(s.label, str(err), overrides)}: {err}") from None


def scenario_for(task: str | None = None, scenario: str | Path | None = None) -> Path:
    """The scenario file for ``--task NAME`` or ``--scenario FILE`` (the paper's task by default)."""
    if task is not None and scenario is not None:
        raise ValueError("give either --task or --scenario")
    if task is not None:
        if task not in TASKS:
            raise ValueError(f"task {task!r} does not exist; choose one of {', '.join(TASKS)}")
        return TASKS[task]
    return Path(scenario) if scenario is not None else PAPER_TASK
