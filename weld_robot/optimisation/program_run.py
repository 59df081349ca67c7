"""The weld program's optimisation run: NSGA-II (or SMS-EMOA: :mod:`.algorithms`) over
:class:`weld_robot.optimisation.program_problem.ProgramProblem`, its rows scored in a local process
pool (each worker building the air moves' plans once) or in this process (``workers`` 1), with a
checkpoint after every generation: started again on the same folder it resumes, and a checkpoint of
another problem or other settings is refused saying what differs (as :mod:`.run` does)."""
from __future__ import annotations

import dataclasses as dc
import itertools
import math
import pickle
import time
from functools import partial
from pathlib import Path
from typing import Callable

import numpy as np
from pymoo.termination import get_termination

from weld_robot.atomic import write_atomic
from weld_robot.optimisation.algorithms import check_algorithm, make_algorithm
from weld_robot.optimisation.config import same_problem
from weld_robot.optimisation.frame import feasible_front
from weld_robot.optimisation.program_problem import (ProgramProblem, WeldProgramProblem, evaluate_program_rows,
                                                     worker_air_plans)
from weld_robot.optimisation.runner import start_pool


@dc.dataclass(frozen=True)
class ProgramRunSettings:
    """One run of the optimiser on a program problem."""
    problem: ProgramProblem
    pop: int = 40
    gen: int = 40
    seed: int = 1
    workers: int = 2
    algorithm: str = "nsga2"

    def __post_init__(self) -> None:
        check_algorithm(self.algorithm)

    def key(self) -> dict:
        return {"pop": self.pop, "gen": self.gen, "seed": self.seed, "algorithm": self.algorithm,
                "problem": self.problem.identity()}


class ProgramRunner:
    """Scores rows in a spawned process pool of ``workers`` (each warmed with the problem's air
    plans) or, with one worker, in this process.  Use as a context manager."""

    def __init__(self, problem: ProgramProblem, workers: int = 2) -> None:
        self.problem, self.workers = problem, workers
        self._pool = start_pool(workers, worker_air_plans, (problem,)) if workers > 1 else None

    def __call__(self, X: np.ndarray) -> list[dict]:
        X = np.atleast_2d(np.asarray(X, float))
        fn = partial(evaluate_program_rows, self.problem)
        if self._pool is None:
            return fn(X)
        size = max(1, math.ceil(len(X) / self.workers))
        parts = [X[i:i + size] for i in range(0, len(X), size)]
        return list(itertools.chain.from_iterable(self._pool.map(fn, parts, chunksize=1)))

    def __enter__(self) -> "ProgramRunner":
        return self

    def __exit__(self, kind, *exc) -> None:
        if self._pool is not None:
            if kind is None:
                self._pool.close()
                self._pool.join()
            else:
                self._pool.terminate()          # Ctrl-C or an error: the workers go at once
            self._pool = None


def initial_rows(run: ProgramRunSettings) -> np.ndarray:
    """The first population (pop, n_var): the problem's seeds, then rows drawn uniformly in the
    bounds with the run's seed."""
    lo, hi = run.problem.bounds()
    seeds = np.array(run.problem.seeds[:run.pop]).reshape(-1, len(lo))
    rng = np.random.default_rng(run.seed)
    return np.vstack([seeds, lo + (hi - lo) * rng.random((run.pop - len(seeds), len(lo)))])


def _check_resumable(state: dict, run: ProgramRunSettings, ckpt: Path) -> None:
    theirs, mine = state.get("key", {}), run.key()
    diff = [f"{k} = {theirs.get(k)} there, {mine[k]} here" for k in ("pop", "gen", "seed", "algorithm")
            if theirs.get(k) != mine[k]]
    diff += same_problem(theirs.get("problem", {}), mine["problem"])
    if diff:
        raise ValueError(f"{ckpt} is another run: " + "; ".join(diff) + "; use another --out, or the same settings to resume")


def run_program_optimisation(run: ProgramRunSettings, out_dir: str | Path, log: Callable[[str], None] = print,
                             on_generation: Callable[[dict], None] | None = None) -> dict:
    """Run (or resume) the optimisation in ``out_dir`` (``checkpoint.pkl``); ``on_generation(state)``
    after each generation's checkpoint with ``history`` and ``evaluations`` (every row evaluated:
    generation, X, F, G, status).  Returns the final front (X, F, G, status), the history, the
    evaluations and the number of evaluations."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt = out_dir / "checkpoint.pkl"
    state = pickle.loads(ckpt.read_bytes()) if ckpt.exists() else None
    if state is not None:
        _check_resumable(state, run, ckpt)
    with ProgramRunner(run.problem, run.workers) as runner:
        problem = WeldProgramProblem(run.problem, runner)
        if state is not None:
            algorithm, history, evaluations = state["algorithm"], state["history"], state["evaluations"]
            algorithm.problem = problem
            algorithm.evaluator.n_eval = state["n_eval"]
            log(f"resuming after generation {algorithm.n_gen - 1} ({state['n_eval']} evaluations) in {out_dir}")
        else:
            algorithm = make_algorithm(run.pop, run.algorithm)
            algorithm.initialization.sampling = initial_rows(run)
            algorithm.setup(problem, termination=get_termination("n_gen", run.gen), seed=run.seed, verbose=False)
            history, evaluations = [], []
        t0 = time.time()
        done_here = 0
        while algorithm.has_next():
            algorithm.next()
            done_here += 1
            done = algorithm.n_gen - 1
            off, opt = algorithm.off, algorithm.opt
            front = feasible_front(opt.get("F"), opt.get("G"))
            evaluations += [{"generation": done, "X": x, "F": f, "G": g, "status": str(st) if st else "ok"}
                            for x, f, g, st in zip(off.get("X"), off.get("F"), off.get("G"), off.get("status"))]
            best = float(front[:, 0].min()) if len(front) else float("nan")
            elapsed = time.time() - t0
            history.append({"generation": done, "evaluations": algorithm.evaluator.n_eval, "front_size": len(front),
                            "least_cycle_s": best, "elapsed_s": elapsed})
            write_atomic(ckpt, pickle.dumps({"algorithm": algorithm, "history": history, "evaluations": evaluations,
                                             "key": run.key(), "n_eval": algorithm.evaluator.n_eval}))
            if on_generation is not None:
                on_generation({"history": history, "evaluations": evaluations})
            left = (run.gen - done) * elapsed / done_here
            log(f"gen {done:3d}/{run.gen}: {algorithm.evaluator.n_eval} evaluations, feasible front {len(front)}, "
                f"least cycle {best:.3f} s, ~{left:.0f} s left")
    opt = algorithm.opt
    return {"X": opt.get("X"), "F": opt.get("F"), "G": opt.get("G"),
            "status": [s if s is not None else "ok" for s in opt.get("status")],
            "history": history, "evaluations": evaluations, "n_eval": algorithm.evaluator.n_eval}
