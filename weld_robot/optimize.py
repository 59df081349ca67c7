"""NSGA-II over the dual-S limits (paper Sec 4.5, 5.1): the problem, the run and its files.

The problem only evaluates (pymoo's core/problem.py style): each x = (v_max, a_max, j_max) is a
dual-S timing of the weld arc, scored by simulating its candidate diagram; F = (Ob1 s, Ob2 J,
Ob3 mm), G = Eq 58's four normalised constraints (<= 0).  A candidate whose simulation fails is
scored F = FAILED_F, G = +1 with ``status`` set to the reason, and the run goes on.

The run (:func:`run_nsga2`) chooses the algorithm (NSGA-II, SBX and PM with eta = 20, as the paper),
the seed, the runner (a local process pool by default, a Dask scheduler when given) and writes a
checkpoint after every generation; started again on the same folder it resumes.
"""
from __future__ import annotations

import csv
import dataclasses as dc
import io
import os
import pickle
import time
from pathlib import Path
from typing import Callable

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import ElementwiseProblem
from pymoo.indicators.hv import HV
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.termination import get_termination

from weld_robot.candidate import CandidateEvaluator, EvaluatorSettings
from weld_robot.objectives import CONSTRAINTS
from weld_robot.params import DEFAULT_PARAMS, load_params
from weld_robot.profiles import DoubleS

FAILED_F = 1e6           # objective value given to a failed candidate
_EVALUATORS: dict = {}   # per process: (params path, settings) -> CandidateEvaluator


def worker_evaluator(params_path: str, settings: EvaluatorSettings) -> CandidateEvaluator:
    """The evaluator of this process, built once (no Drake object crosses a process boundary)."""
    key = (params_path, settings)
    if key not in _EVALUATORS:
        _EVALUATORS[key] = CandidateEvaluator(load_params(params_path), settings=settings)
    return _EVALUATORS[key]


class WeldTrajectoryProblem(ElementwiseProblem):
    """x = [v_max m/s, a_max m/s^2, j_max m/s^3] within Sec 5.1's bounds; see the module doc."""

    def __init__(self, params_path: str | Path = DEFAULT_PARAMS,
                 settings: EvaluatorSettings = EvaluatorSettings(), **kwargs) -> None:
        p = load_params(params_path)
        self.params_path, self.settings = str(params_path), settings
        super().__init__(n_var=3, n_obj=3, n_ieq_constr=len(CONSTRAINTS),
                         xl=np.array(p.task.lower), xu=np.array(p.task.upper), **kwargs)

    def _evaluate(self, x, out, *args, **kwargs) -> None:
        try:
            ev = worker_evaluator(self.params_path, self.settings)
            m, _ = ev.evaluate(DoubleS(0.0, ev.length, *map(float, x)))
            out["F"] = [m["Ob1_s"], m["Ob2_J"], m["Ob3_mm"]]
            out["G"] = [m["constraints"][c] for c in CONSTRAINTS]
            out["status"] = "ok"
        except (ValueError, RuntimeError, np.linalg.LinAlgError) as err:
            out["F"] = [FAILED_F] * 3
            out["G"] = [1.0] * len(CONSTRAINTS)
            out["status"] = f"failed: {err}"


@dc.dataclass
class RunSettings:
    pop: int = 50
    gen: int = 50
    seed: int = 1
    workers: int = 2
    scheduler: str | None = None
    settings: EvaluatorSettings = dc.field(default_factory=EvaluatorSettings)
    params_path: str = str(DEFAULT_PARAMS)


def make_algorithm(pop: int) -> NSGA2:
    """NSGA-II with the paper's operators: SBX and polynomial mutation, distribution index 20."""
    return NSGA2(pop_size=pop, crossover=SBX(eta=20, prob=0.9), mutation=PM(eta=20),
                 eliminate_duplicates=True)


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)


_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _runner(run: RunSettings):
    """(elementwise runner, closer) for the settings: Dask, a process pool, or in-process."""
    if run.scheduler:
        from dask.distributed import Client
        from pymoo.parallelization.dask import DaskParallelization
        client = Client(run.scheduler)
        return DaskParallelization(client), client.close
    if run.workers > 1:
        import multiprocessing as mp
        # one BLAS thread per worker: the workers' small matrix products would otherwise
        # oversubscribe the cores (the variables are read when a spawned worker imports numpy)
        saved = {k: os.environ.get(k) for k in _THREAD_VARS}
        os.environ.update({k: "1" for k in _THREAD_VARS})
        try:
            pool = mp.get_context("spawn").Pool(run.workers)
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        from pymoo.parallelization.starmap import StarmapParallelization
        return StarmapParallelization(pool.starmap), lambda: (pool.close(), pool.join())
    from pymoo.core.problem import LoopedElementwiseEvaluation
    return LoopedElementwiseEvaluation(), lambda: None


HV_REF = np.array([1.1, 1.1, 1.1])   # hypervolume reference in objectives scaled to [0, 1] by the bounds


def hypervolume(F: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> float:
    if len(F) == 0:
        return 0.0
    Fn = (F - ideal) / np.where(nadir > ideal, nadir - ideal, 1.0)
    return float(HV(ref_point=HV_REF)(Fn))


def run_nsga2(run: RunSettings, out_dir: str | Path,
              log: Callable[[str], None] = print) -> dict:
    """Run (or resume) the optimisation; writes checkpoint.pkl, history.csv and evaluations.csv in
    ``out_dir`` after every generation.  Returns the final population's arrays."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt = out_dir / "checkpoint.pkl"
    runner, close = _runner(run)
    problem = WeldTrajectoryProblem(run.params_path, run.settings, elementwise_runner=runner)
    if ckpt.exists():
        state = pickle.loads(ckpt.read_bytes())
        if (state["pop"], state["seed"], state["gen"]) != (run.pop, run.seed, run.gen):
            close()
            raise ValueError(f"{ckpt} is a run with pop={state['pop']}, seed={state['seed']}, "
                             f"gen={state['gen']}; use another --out or the same settings")
        algorithm, history = state["algorithm"], state["history"]
        algorithm.problem = problem
        algorithm.evaluator.n_eval = state["n_eval"]
        log(f"resuming after generation {algorithm.n_gen - 1} ({state['n_eval']} evaluations) in {out_dir}")
    else:
        algorithm = make_algorithm(run.pop)
        algorithm.setup(problem, termination=get_termination("n_gen", run.gen), seed=run.seed,
                        verbose=False)
        history = []
    t_start = time.time()
    gens_done_here = 0
    try:
        while algorithm.has_next():
            algorithm.next()
            gens_done_here += 1
            pop = algorithm.pop
            F, G = pop.get("F"), pop.get("G")
            feas = np.all(G <= 0, axis=1)
            opt = algorithm.opt
            Fo = opt.get("F")[np.all(opt.get("G") <= 0, axis=1)]
            # hypervolume in objectives scaled by the first generation's (feasible) range
            if history:
                ideal, nadir = np.array(history[0]["ideal"]), np.array(history[0]["nadir"])
            else:
                first = F[feas] if feas.any() else F
                ideal, nadir = first.min(axis=0), first.max(axis=0)
            hv = hypervolume(Fo, ideal, nadir)
            elapsed = time.time() - t_start
            done = algorithm.n_gen - 1          # pymoo counts the next generation
            left = (run.gen - done) * elapsed / gens_done_here
            row = {"generation": done, "evaluations": algorithm.evaluator.n_eval,
                   "feasible": int(feas.sum()), "front_size": len(Fo), "hypervolume": hv,
                   "elapsed_s": elapsed}
            if not history:
                row["ideal"], row["nadir"] = ideal.tolist(), nadir.tolist()
            history.append(row)
            _append_evaluations(out_dir / "evaluations.csv", pop, done)
            problem_runner = problem.elementwise_runner
            problem.elementwise_runner = None
            blob = pickle.dumps({"algorithm": algorithm, "history": history, "pop": run.pop,
                                 "seed": run.seed, "gen": run.gen,
                                 "n_eval": algorithm.evaluator.n_eval})
            problem.elementwise_runner = problem_runner
            _atomic_write(ckpt, blob)
            _write_history(out_dir / "history.csv", history)
            log(f"gen {done:3d}/{run.gen}: {algorithm.evaluator.n_eval} evaluations, "
                f"{int(feas.sum())}/{len(pop)} feasible, front {len(Fo)}, hypervolume {hv:.4f}, "
                f"~{left:.0f} s left")
    finally:
        close()
    opt = algorithm.opt
    return {"X": opt.get("X"), "F": opt.get("F"), "G": opt.get("G"),
            "status": [s if s is not None else "ok" for s in opt.get("status")],
            "history": history, "n_eval": algorithm.evaluator.n_eval}


def _write_history(path: Path, history: list[dict]) -> None:
    cols = ["generation", "evaluations", "feasible", "front_size", "hypervolume", "elapsed_s"]
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(cols)
    for h in history:
        w.writerow([h[c] for c in cols])
    _atomic_write(path, buf.getvalue().encode())


def _append_evaluations(path: Path, pop, gen: int) -> None:
    """Every individual of the generation (new or survivor), one row each."""
    rows = []
    for ind in pop:
        status = ind.get("status") or "ok"
        rows.append([gen, *ind.X, *ind.F, *ind.G, status])
    new = not path.exists()
    text = io.StringIO()
    w = csv.writer(text)
    if new:
        w.writerow(["generation", "v_max", "a_max", "j_max", "Ob1_s", "Ob2_J", "Ob3_mm",
                    *[f"g_{c}" for c in CONSTRAINTS], "status"])
    w.writerows(rows)
    with open(path, "a") as f:
        f.write(text.getvalue())
