"""A program optimisation's files: front.csv (the final front: each air move's law and limit
fractions, the objectives, Eq 58's constraints), history.csv (per generation) and chosen.json
(the front's program with the least cycle time that holds Eq 58 with every arc within its
tolerance, evaluated again on the command's plans)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import CONSTRAINTS
from weld_robot.optimisation.program_problem import OBJECTIVES, ProgramProblem
from weld_robot.reports.files import write_csv, write_json


def variable_names(problem: ProgramProblem) -> list[str]:
    return [f"move{k + 1}_{v}" for k in range(problem.moves) for v in ("law", "k_v", "k_a", "k_j")]


def write_front(res: dict, problem: ProgramProblem, path: str | Path) -> Path:
    """front.csv: per point the decoded laws, the variables, the objectives, the constraints,
    whether it is feasible and its status."""
    header = (variable_names(problem) + list(OBJECTIVES) + [f"g_{c}" for c in CONSTRAINTS]
              + ["feasible", "status"])
    rows = []
    for x, f, g, st in zip(res["X"], res["F"], res["G"], res["status"]):
        decoded = problem.decode(x)
        values = [v for name, scale in decoded for v in (name, *scale)]
        rows.append(values + list(f) + list(g) + [bool(np.all(g <= 0)), st])
    return write_csv(path, header, rows)


def write_history(history: list[dict], path: str | Path) -> Path:
    """history.csv: one row per generation."""
    keys = list(history[0]) if history else ["generation"]
    return write_csv(path, keys, [[h[k] for k in keys] for h in history])


def write_chosen(chosen: dict, path: str | Path) -> Path:
    """chosen.json."""
    return write_json(chosen, path)
