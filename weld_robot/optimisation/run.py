"""The NSGA-II run (paper Sec 4.5, 5.1): algorithm, seed, runner, hypervolume frame, checkpoints.

* Algorithm: NSGA-II with SBX and polynomial mutation, distribution index 20 (as the paper); or,
  beyond the paper, SMS-EMOA with the same operators, which keeps the population that adds the
  most hypervolume, measured in the run's fixed frame and reference point, instead of NSGA-II's
  crowding distance (``algorithm="sms-emoa"``).
* Runner (:class:`BatchRunner`): the population is split into batches that are simulated in a
  local process pool (default 2 workers, each building its evaluator once), on a Dask cluster
  (``scheduler``), or in this process (``workers=1``).  A candidate's result does not depend on
  the batch it ran in, so the front does not depend on the worker count or the batch size.
* Hypervolume: in a fixed frame derived once from the problem (:func:`objective_frame`, from the
  bounds' corners), never from a generation; comparable between runs of the same problem.
* Checkpoint: after every generation ``checkpoint.pkl`` (atomic) holds the algorithm, the history
  and every evaluation; started again on the same folder the run resumes.  What a generation
  means for result files is the caller's ``on_generation``.
"""
from __future__ import annotations

import dataclasses as dc
import itertools
import math
import os
import pickle
import time
from functools import partial
from pathlib import Path
from typing import Callable

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.moo.sms import SMSEMOA, LeastHypervolumeContributionSurvival, cv_and_dom_tournament
from pymoo.core.algorithm import Algorithm
from pymoo.indicators.hv import HV
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.selection.tournament import TournamentSelection
from pymoo.termination import get_termination

from weld_robot.atomic import write_atomic
from weld_robot.optimisation.problem import ProblemSpec, WeldTrajectoryProblem, evaluate_rows, worker_evaluator

HV_REFERENCE = 1.1        # reference point, in objectives scaled to [0, 1] by the frame
ALGORITHM_NAMES = {"nsga2": "NSGA-II", "sms-emoa": "SMS-EMOA"}    # what --algorithm takes, and its name
ALGORITHMS = tuple(ALGORITHM_NAMES)


@dc.dataclass
class RunSettings:
    pop: int = 50
    gen: int = 50
    seed: int = 1
    workers: int = 2
    scheduler: str | None = None
    batch: int | None = None         # candidates per batch; None: the population split over the workers
    spec: ProblemSpec = dc.field(default_factory=ProblemSpec)
    algorithm: str = "nsga2"         # one of ALGORITHMS

    def __post_init__(self) -> None:
        check_algorithm(self.algorithm)


def check_algorithm(algorithm: str) -> None:
    """ValueError unless ``algorithm`` is one of ALGORITHMS."""
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm {algorithm!r} does not exist; choose one of {', '.join(ALGORITHMS)}")


def make_algorithm(pop: int, algorithm: str = "nsga2", frame: "ObjectiveFrame | None" = None) -> Algorithm:
    """The paper's operators (SBX and polynomial mutation, distribution index 20) in NSGA-II, or
    in SMS-EMOA (as many offspring per generation as the population, like NSGA-II; its survival
    measures the hypervolume in ``frame``, which it needs)."""
    check_algorithm(algorithm)
    operators = {"crossover": SBX(eta=20, prob=0.9), "mutation": PM(eta=20), "eliminate_duplicates": True}
    if algorithm == "sms-emoa":
        if frame is None:
            raise ValueError("SMS-EMOA needs the run's objective frame (its survival measures hypervolume in it)")
        return SMSEMOA(pop_size=pop, n_offsprings=pop, selection=TournamentSelection(func_comp=_sms_tournament),
                       survival=FrameHypervolumeSurvival(frame), normalize=False, **operators)
    return NSGA2(pop_size=pop, **operators)


class FrameHypervolumeSurvival(LeastHypervolumeContributionSurvival):
    """SMS-EMOA's survival (non-dominated sorting, then from the last front that does not fit, the
    point of least hypervolume contribution dropped one at a time) with the contributions taken
    in a fixed :class:`ObjectiveFrame` and its reference point ``HV_REFERENCE``: the indicator the
    run reports, rather than pymoo's default (the population's own range, reference 11)."""

    def __init__(self, frame: "ObjectiveFrame") -> None:
        super().__init__(eps=HV_REFERENCE - 1.0)
        self.frame = frame

    def _do(self, problem, pop, *args, n_survive=None, ideal=None, nadir=None, **kwargs):
        lo, hi = self.frame.bounds()
        return super()._do(problem, pop, *args, n_survive=n_survive, ideal=lo, nadir=hi, **kwargs)


def _sms_tournament(pop, P, *args, **kwargs):
    """SMS-EMOA's own binary tournament (feasibility, then dominance), through a module-level
    function: pymoo's is wrapped in a local closure, which the checkpoint could not pickle."""
    return cv_and_dom_tournament(pop, P, *args, **kwargs)


_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _warm(spec: ProblemSpec) -> None:
    worker_evaluator(spec)


class BatchRunner:
    """Scores rows x in batches: a process pool, a Dask cluster, or this process.

    Use as a context manager, or call :meth:`close`.
    """

    def __init__(self, spec: ProblemSpec, workers: int = 2, scheduler: str | None = None,
                 batch: int | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers = {workers} must be >= 1")
        if batch is not None and batch < 1:
            raise ValueError(f"batch = {batch} must be >= 1")
        self.spec, self.batch = spec, batch
        self._pool = self._client = None
        if scheduler:
            from dask.distributed import Client
            self._client = Client(scheduler)
            self.workers = max(1, len(self._client.scheduler_info()["workers"]))
        else:
            self.workers = workers
            if workers > 1:
                import multiprocessing as mp
                # one BLAS thread per worker: the workers' small matrix products would otherwise
                # oversubscribe the cores (the variables are read when a spawned worker imports numpy)
                saved = {k: os.environ.get(k) for k in _THREAD_VARS}
                os.environ.update({k: "1" for k in _THREAD_VARS})
                try:
                    self._pool = mp.get_context("spawn").Pool(workers, initializer=_warm, initargs=(spec,))
                finally:
                    for k, v in saved.items():
                        if v is None:
                            os.environ.pop(k, None)
                        else:
                            os.environ[k] = v

    def batches(self, X: np.ndarray) -> list[np.ndarray]:
        size = self.batch or max(1, math.ceil(len(X) / self.workers))
        return [X[i:i + size] for i in range(0, len(X), size)]

    def __call__(self, X: np.ndarray) -> list[dict]:
        """One result dict (F, G, status) per row of X, in order."""
        parts = self.batches(np.atleast_2d(np.asarray(X, float)))
        fn = partial(evaluate_rows, self.spec)
        if self._client is not None:
            done = self._client.gather(self._client.map(fn, parts, pure=False))
        elif self._pool is not None:
            done = self._pool.map(fn, parts, chunksize=1)
        else:
            done = [fn(p) for p in parts]
        return list(itertools.chain.from_iterable(done))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool.join()
            self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None

    def __enter__(self) -> "BatchRunner":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@dc.dataclass(frozen=True)
class ObjectiveFrame:
    """A fixed normalisation of the objectives: (F - ideal) / (nadir - ideal), reference 1.1."""
    ideal: tuple
    nadir: tuple

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(ideal, upper) that the objectives are scaled to [0, 1] between: the nadir, or ideal + 1
        for an objective of no range."""
        lo, hi = np.array(self.ideal, float), np.array(self.nadir, float)
        return lo, np.where(hi > lo, hi, lo + 1.0)

    def hypervolume(self, F: np.ndarray) -> float:
        """Hypervolume of the points F (m, k) in this frame (0 for none)."""
        F = np.atleast_2d(np.asarray(F, float))
        if F.size == 0:
            return 0.0
        lo, hi = self.bounds()
        return float(HV(ref_point=np.full(F.shape[1], HV_REFERENCE))((F - lo) / (hi - lo)))


def corners(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The 2^n corners (2^n, n) of the box [lower, upper]."""
    return np.array(list(itertools.product(*zip(lower, upper))), float)


def objective_frame(runner: Callable[[np.ndarray], list[dict]], spec: ProblemSpec) -> ObjectiveFrame:
    """The frame from the problem alone: each objective's range over the corners of the bounds
    (for the dual-S families the durations of the fastest and slowest corner; likewise energy
    and vibration), scored once."""
    lo, hi = spec.bounds()
    res = [r for r in runner(corners(lo, hi)) if r["status"] == "ok"]
    if not res:
        raise RuntimeError("no corner of the bounds could be simulated: no frame for the hypervolume")
    F = np.array([r["F"] for r in res])
    return ObjectiveFrame(tuple(F.min(axis=0)), tuple(F.max(axis=0)))


def feasible_front(F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """The feasible points of (F, G) (rows)."""
    return F[np.all(G <= 0, axis=1)]


def evaluation_rows(block: dict) -> list[dict]:
    """One dict per individual (generation, X, F, G, status) of a generation's block of arrays."""
    return [{"generation": block["generation"], "X": x, "F": f, "G": g, "status": st}
            for x, f, g, st in zip(block["X"], block["F"], block["G"], block["status"])]


def run_nsga2(run: RunSettings, out_dir: str | Path, log: Callable[[str], None] = print,
              on_generation: Callable[[dict], None] | None = None) -> dict:
    """Run (or resume) the optimisation in ``out_dir`` (``checkpoint.pkl``): NSGA-II, or the
    run's ``algorithm``.

    ``on_generation(state)`` is called after each generation's checkpoint, with ``history``
    (one row per generation), ``evaluations`` (every individual evaluated, with the generation
    that evaluated it), ``frame`` and ``pop`` (the surviving population).  Returns the final
    front's arrays, the history, the evaluations and the frame.
    """
    run.spec.bounds()                               # a bad scenario or bounds: refused before any file
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt = out_dir / "checkpoint.pkl"
    key = {"pop": run.pop, "seed": run.seed, "gen": run.gen, "spec": run.spec, "algorithm": run.algorithm}
    with BatchRunner(run.spec, run.workers, run.scheduler, run.batch) as runner:
        problem = WeldTrajectoryProblem(run.spec, runner)
        if ckpt.exists():
            state = pickle.loads(ckpt.read_bytes())
            if "blocks" not in state:
                raise ValueError(f"{ckpt} was written by an older version of weld_robot (it keeps no "
                                 "evaluation blocks); use another --out or delete it")
            if state["key"] != key:
                k = state["key"]
                raise ValueError(f"{ckpt} is a run with pop={k['pop']}, seed={k['seed']}, gen={k['gen']} "
                                 f"(law {k['spec'].law}, vibration {k['spec'].vibration}, algorithm "
                                 f"{k.get('algorithm', 'nsga2')}); use another --out or the same settings")
            algorithm, history, blocks, frame = (state[k] for k in ("algorithm", "history", "blocks", "frame"))
            evaluations = [row for block in blocks for row in evaluation_rows(block)]
            algorithm.problem = problem
            algorithm.evaluator.n_eval = state["n_eval"]
            log(f"resuming after generation {algorithm.n_gen - 1} ({state['n_eval']} evaluations) in {out_dir}")
        else:
            frame = objective_frame(runner, run.spec)
            algorithm = make_algorithm(run.pop, run.algorithm, frame)
            algorithm.setup(problem, termination=get_termination("n_gen", run.gen), seed=run.seed,
                            verbose=False)
            history, blocks, evaluations = [], [], []
            log(f"hypervolume frame (from the bounds' corners): ideal {np.round(frame.ideal, 6).tolist()}, "
                f"nadir {np.round(frame.nadir, 6).tolist()}, reference {HV_REFERENCE}")
        t_start = time.time()
        gens_done_here = 0
        while algorithm.has_next():
            algorithm.next()
            gens_done_here += 1
            pop = algorithm.pop
            F, G = pop.get("F"), pop.get("G")
            feas = np.all(G <= 0, axis=1)
            opt = algorithm.opt
            front = feasible_front(opt.get("F"), opt.get("G"))
            hv = frame.hypervolume(front)
            elapsed = time.time() - t_start
            done = algorithm.n_gen - 1          # pymoo counts the next generation
            left = (run.gen - done) * elapsed / gens_done_here
            history.append({"generation": done, "evaluations": algorithm.evaluator.n_eval,
                            "feasible": int(feas.sum()), "front_size": len(front),
                            "hypervolume": hv, "elapsed_s": elapsed})
            # what this generation evaluated (its offspring; at generation 1 the initial population),
            # kept as one block of arrays so that the checkpoint stays quick to write
            off = algorithm.off
            blocks.append({"generation": done, "X": off.get("X"), "F": off.get("F"), "G": off.get("G"),
                           "status": [str(st) if st else "ok" for st in off.get("status")]})
            evaluations += evaluation_rows(blocks[-1])
            blob = pickle.dumps({"algorithm": algorithm, "history": history, "blocks": blocks,
                                 "frame": frame, "key": key, "n_eval": algorithm.evaluator.n_eval})
            write_atomic(ckpt, blob)
            if on_generation is not None:
                on_generation({"history": history, "evaluations": evaluations, "frame": frame, "pop": pop})
            log(f"gen {done:3d}/{run.gen}: {algorithm.evaluator.n_eval} evaluations, "
                f"{int(feas.sum())}/{len(pop)} feasible, front {len(front)}, hypervolume {hv:.4f}, "
                f"~{left:.0f} s left")
    opt = algorithm.opt
    return {"X": opt.get("X"), "F": opt.get("F"), "G": opt.get("G"),
            "status": [s if s is not None else "ok" for s in opt.get("status")],
            "history": history, "evaluations": evaluations, "frame": frame,
            "n_eval": algorithm.evaluator.n_eval, "algorithm": run.algorithm}
