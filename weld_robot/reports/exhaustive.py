"""The exhaustive grid's files (grid.csv, front.csv, frame.json) and the NSGA-II front held to it:
its hypervolume as a fraction of the grid front's, in the one frame both runs derive from the
problem."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import CONSTRAINTS, objective_names
from weld_robot.optimisation.config import ProblemConfig, same_problem
from weld_robot.optimisation.exhaustive import front_indices, greedy_subset
from weld_robot.optimisation.frame import ObjectiveFrame
from weld_robot.reports.files import write_csv, write_json
from weld_robot.reports.optimisation import frame_record, variable_names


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


def against_exhaustive(res: dict, grid_dir: str | Path, vibration: str = "eq57") -> dict:
    """The NSGA-II run held to the exhaustive grid front, in the optimisation's frame (which must
    be the grid's: the same problem): the hypervolume of its final front (the final population's
    non-dominated feasible points) and of every evaluation's non-dominated feasible points, each
    also as a fraction of the grid front's; and, as the scale a front of the final front's size
    is held to, the fraction that as many points of the grid front reach (greedy subset).
    ``front`` holds the grid front's objectives."""
    F_grid, frame, objectives = read_front(grid_dir)
    mine = res["frame"]
    if objectives != objective_names(vibration) or not (
            np.allclose(frame.ideal, mine.ideal, rtol=1e-9) and np.allclose(frame.nadir, mine.nadir, rtol=1e-9)):
        raise ValueError(f"{grid_dir} is the grid of another problem (objectives {objectives}, ideal "
                         f"{list(frame.ideal)}, nadir {list(frame.nadir)}; this run: "
                         f"{objective_names(vibration)}, {list(mine.ideal)}, {list(mine.nadir)})")
    hv_grid = mine.hypervolume(F_grid)
    final = res["F"][np.all(res["G"] <= 0, axis=1)]
    F_all = np.array([e["F"] for e in res["evaluations"]]).reshape(-1, 3)
    G_all = np.array([e["G"] for e in res["evaluations"]]).reshape(len(F_all), -1)
    archive = F_all[front_indices(F_all, G_all)]
    out = {"grid_dir": str(grid_dir), "grid_front_size": len(F_grid), "hypervolume_exhaustive": hv_grid}
    for name, F in (("final_front", final), ("every_evaluation", archive)):
        hv = mine.hypervolume(F)
        out[name] = {"points": len(F), "hypervolume": hv, "fraction": hv / hv_grid if hv_grid > 0 else float("nan")}
    k = min(len(final), len(F_grid))
    if k and hv_grid > 0:
        hv = greedy_subset(F_grid, mine, k)[1]
        out["grid_subset_of_final_size"] = {"points": k, "hypervolume": hv, "fraction": hv / hv_grid}
    return out | {"front": F_grid}


def without_front(quality: dict) -> dict:
    """An :func:`against_exhaustive` result without the grid front's objectives: what
    exhaustive.json and summaries keep."""
    return {k: v for k, v in quality.items() if k != "front"}


def write_front_quality(res: dict, grid_dir: str | Path, out_dir: str | Path, vibration: str = "eq57") -> dict:
    """:func:`against_exhaustive` written to OUT/exhaustive.json (without the grid front)."""
    q = against_exhaustive(res, grid_dir, vibration)
    write_json(without_front(q), Path(out_dir) / "exhaustive.json")
    return q
