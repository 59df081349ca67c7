"""The exhaustive grid's files (grid.csv, front.csv, frame.json, grid.json), read back and
written, and exhaustive.json: the NSGA-II front held to it (its hypervolume as a fraction of the
grid front's, in the one frame both runs derive from the problem:
:func:`weld_robot.studies.exhaustive.against_exhaustive`)."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import CONSTRAINTS
from weld_robot.optimisation.config import ProblemConfig, same_problem
from weld_robot.optimisation.frame import ObjectiveFrame
from weld_robot.reports.files import write_csv, write_json
from weld_robot.reports.optimisation import frame_record, variable_names
from weld_robot.studies.exhaustive import without_front


def write_exhaustive(res: dict, out_dir: str | Path, n: int, problem: ProblemConfig) -> dict:
    """grid.csv (every point: variables, objectives, constraints, status), front.csv (the
    non-dominated feasible points) and frame.json; returns the summary written to grid.json
    (with the problem's identity)."""
    out_dir = Path(out_dir)
    variables, objectives = variable_names(problem.law), problem.objectives
    header = [*variables, *objectives, *[f"g_{c}" for c in CONSTRAINTS], "feasible", "status"]
    feasible = np.all(res["G"] <= 0, axis=1)
    rows = lambda idx: ([*res["X"][i], *res["F"][i], *res["G"][i], bool(feasible[i]), res["status"][i]]
                        for i in idx)
    write_csv(out_dir / "grid.csv", header, rows(range(len(res["X"]))))
    front = res["front"][np.argsort(res["F"][res["front"], 0], kind="stable")]
    write_csv(out_dir / "front.csv", header, rows(front))
    write_json(frame_record(res["frame"], objectives), out_dir / "frame.json")
    summary = {"grid_per_variable": n, "points": len(res["X"]), "feasible": int(feasible.sum()),
               "failed": sum(s != "ok" for s in res["status"]), "front_size": len(front),
               "hypervolume": res["frame"].hypervolume(res["F"][front]), "seconds": res["elapsed_s"],
               "problem": problem.identity()}
    write_json(summary, out_dir / "grid.json")
    return summary


def check_same_problem(grid_dir: str | Path, problem: ProblemConfig) -> None:
    """Refuse (ValueError naming what differs) a grid folder written for another problem."""
    grid_dir = Path(grid_dir)
    read_front(grid_dir)
    theirs = json.loads((grid_dir / "grid.json").read_text())["problem"]
    diff = same_problem(theirs, problem.identity())
    if diff:
        raise ValueError(f"{grid_dir} is the grid of another problem: " + "; ".join(diff))


def read_front(grid_dir: str | Path) -> tuple[np.ndarray, ObjectiveFrame, list[str]]:
    """The grid front's objectives (m, 3), its frame and the objective names, from a folder
    written by :func:`write_exhaustive`."""
    grid_dir = Path(grid_dir)
    for name in ("front.csv", "frame.json", "grid.json"):
        if not (grid_dir / name).exists():
            raise ValueError(f"{grid_dir / name} does not exist: run experiments/exhaustive_front.py "
                             f"--out {grid_dir} first")
    fr = json.loads((grid_dir / "frame.json").read_text())
    with open(grid_dir / "front.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    F = np.array([[float(r[k]) for k in fr["objectives"]] for r in rows]).reshape(-1, 3)
    return F, ObjectiveFrame(tuple(fr["ideal"]), tuple(fr["nadir"])), fr["objectives"]


def write_front_quality(quality: dict, out_dir: str | Path) -> Path:
    """:func:`weld_robot.studies.exhaustive.against_exhaustive`'s result written to
    OUT/exhaustive.json (without the grid front)."""
    return write_json(without_front(quality), Path(out_dir) / "exhaustive.json")
