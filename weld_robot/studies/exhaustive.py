"""The ground-truth front: every point of an N^n grid over the bounds, scored by the same runner
and in the same hypervolume frame as the NSGA-II run, and its non-dominated feasible subset.

The grid is evaluated in chunks; after each chunk ``grid_checkpoint.npz`` (atomic) holds what is
done, so an interrupted run started again on the same folder resumes.
"""
from __future__ import annotations

import heapq
import io
import itertools
import json
import time
from pathlib import Path
from typing import Callable

import numpy as np
from pymoo.util.nds.non_dominated_sorting import find_non_dominated
from weld_robot.progress import progress_bar

from weld_robot.atomic import write_atomic
from weld_robot.optimisation.config import ProblemConfig, same_problem
from weld_robot.evaluation.metrics import objective_names
from weld_robot.optimisation.frame import ObjectiveFrame, objective_frame
from weld_robot.optimisation.runner import BatchRunner

CHUNK = 1000            # grid points between checkpoints


def grid_points(lower: np.ndarray, upper: np.ndarray, n: int) -> np.ndarray:
    """The n^d points (n^d, d) of a uniform grid over [lower, upper], corners included, the
    last variable varying fastest."""
    if n < 2:
        raise ValueError(f"grid = {n} points per variable: at least 2 are needed (the corners)")
    axes = [np.linspace(lo, hi, n) for lo, hi in zip(lower, upper)]
    return np.array(list(itertools.product(*axes)), float)


def front_indices(F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """Indices of the feasible (G <= 0) rows of F (m, k) that no other feasible row dominates."""
    feas = np.flatnonzero(np.all(G <= 0, axis=1))
    return feas[find_non_dominated(F[feas])] if feas.size else feas


def greedy_subset(F: np.ndarray, frame: ObjectiveFrame, k: int) -> tuple[np.ndarray, float]:
    """k rows of F (m, 3) chosen one at a time, each the one that adds the most hypervolume in
    ``frame``: their indices (k,) and hypervolume.  What a front of k points can reach of F's
    hypervolume is at least this (hypervolume is submodular, so greedy is within 1 - 1/e of the
    best k-subset, and in practice close to it).

    Lazily: a point's gain only shrinks as points are chosen (submodularity), so its last
    computed gain bounds its gain now, and only the points whose bound leads are re-evaluated
    (ties go to the lowest index, as a plain argmax would): the same points as re-evaluating
    every gain at every choice (tests/studies/test_exhaustive.py), in less time
    (benchmarks/README.md)."""
    F = np.atleast_2d(np.asarray(F, float))
    if not 1 <= k <= len(F):
        raise ValueError(f"subset of k = {k} points from a front of {len(F)}: 1 <= k <= {len(F)}")
    chosen: list[int] = []
    hv = 0.0
    bounds = [(-np.inf, j, -1) for j in range(len(F))]       # (-gain bound, index, round it is from)
    heapq.heapify(bounds)
    while len(chosen) < k:
        neg_gain, j, rnd = heapq.heappop(bounds)
        if rnd == len(chosen):                                  # fresh this round: the largest gain
            chosen.append(j)
            hv -= neg_gain
        else:
            heapq.heappush(bounds, (hv - frame.hypervolume(F[chosen + [j]]), j, len(chosen)))
    return np.array(chosen), frame.hypervolume(F[chosen])


def grid_bar(total: int, done: int = 0):
    """The grid's progress bar over its points (:func:`weld_robot.progress.progress_bar`)."""
    return progress_bar(total, "grid", "point", done)


def exhaustive_front(problem: ProblemConfig, n: int, out_dir: str | Path, workers: int = 2,
                     scheduler: str | None = None, batch: int = 25,
                     log: Callable[[str], None] = print) -> dict:
    """Score the n^d grid over the problem's bounds (resuming from ``out_dir``); returns ``X``,
    ``F``, ``G``, ``status`` of every point, ``front`` (indices), ``frame`` and ``elapsed_s``."""
    lo, hi = problem.bounds()
    X = grid_points(lo, hi, n)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt = out_dir / "grid_checkpoint.npz"
    m = len(X)
    F, G, status, done = np.zeros((m, 3)), np.zeros((m, 4)), np.full(m, "", dtype=object), 0
    key = json.dumps({"problem": problem.identity(), "grid": n}, sort_keys=True)
    if ckpt.exists():
        saved = np.load(ckpt, allow_pickle=False)
        if str(saved["key"]) != key:
            theirs = json.loads(str(saved["key"])) if str(saved["key"]).startswith("{") else {}
            diff = same_problem(theirs.get("problem", {}), problem.identity())
            if theirs.get("grid") != n:
                diff.append(f"grid ({theirs.get('grid')} points per variable there, {n} here)")
            raise ValueError(f"{ckpt} is another grid: " + "; ".join(diff or ["written by an older version"])
                             + "; use another --out, or the same settings to resume")
        done = int(saved["done"])
        F[:done], G[:done], status[:done] = saved["F"], saved["G"], saved["status"]
        frame = ObjectiveFrame(tuple(saved["ideal"]), tuple(saved["nadir"]))
        log(f"resuming the grid after {done}/{m} points in {out_dir}")
    t0, first = time.perf_counter(), done
    with BatchRunner(problem, workers, scheduler, batch) as runner, grid_bar(m, done) as bar:
        if not done:
            frame = objective_frame(runner, problem)
        while done < m:
            stop = min(m, done + CHUNK)
            for k, r in enumerate(runner(X[done:stop]), start=done):
                F[k], G[k], status[k] = r["F"], r["G"], r["status"]
            bar.update(stop - done)
            done = stop
            buf = io.BytesIO()
            np.savez(buf, key=key, done=done, F=F[:done], G=G[:done], status=status[:done].astype(str),
                     ideal=frame.ideal, nadir=frame.nadir)
            write_atomic(ckpt, buf.getvalue())
            rate = (done - first) / max(time.perf_counter() - t0, 1e-9)
            log(f"grid {done}/{m} points, ~{(m - done) / rate:.0f} s left")
    return {"X": X, "F": F, "G": G, "status": status.tolist(), "front": front_indices(F, G),
            "frame": frame, "elapsed_s": time.perf_counter() - t0}


def against_exhaustive(res: dict, grid: tuple[np.ndarray, ObjectiveFrame, list[str]], grid_dir: str | Path,
                       vibration: str = "eq57") -> dict:
    """The NSGA-II run held to the exhaustive grid front, in the optimisation's frame (which must
    be the grid's: the same problem): the hypervolume of its final front (the final population's
    non-dominated feasible points) and of every evaluation's non-dominated feasible points, each
    also as a fraction of the grid front's; and, as the scale a front of the final front's size
    is held to, the fraction that as many points of the grid front reach (greedy subset).
    ``grid``: the grid front's objectives, frame and objective names, as read from ``grid_dir``;
    ``front`` holds the grid front's objectives."""
    F_grid, frame, objectives = grid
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
