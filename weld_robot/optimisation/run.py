"""The optimisation run (paper Sec 4.5, 5.1): the generation loop, its progress, and checkpoints.

* Algorithm (:mod:`.algorithms`): NSGA-II as the paper, or SMS-EMOA beyond it.
* Runner (:mod:`.runner`): batches in a process pool, on a Dask cluster or in this process.
* Hypervolume (:mod:`.frame`): in a fixed frame derived once from the problem.
* Checkpoint: after every generation ``checkpoint.pkl`` (atomic) holds the algorithm, the history
  and every evaluation; started again on the same folder the run resumes, and a checkpoint of
  another problem or other settings is refused saying what differs.  What a generation means for
  result files is the caller's ``on_generation``.
"""
from __future__ import annotations

import dataclasses as dc
import pickle
import time
from pathlib import Path
from typing import Callable

import numpy as np
from pymoo.termination import get_termination

from weld_robot.atomic import write_atomic
from weld_robot.optimisation.algorithms import check_algorithm, make_algorithm
from weld_robot.optimisation.config import ProblemConfig, same_problem
from weld_robot.optimisation.frame import HV_REFERENCE, feasible_front, objective_frame
from weld_robot.optimisation.problem import WeldTrajectoryProblem
from weld_robot.optimisation.runner import BatchRunner


@dc.dataclass(frozen=True)
class RunSettings:
    """One run of the optimiser on a problem."""
    problem: ProblemConfig
    pop: int = 50
    gen: int = 50
    seed: int = 1
    workers: int = 2
    scheduler: str | None = None
    batch: int | None = None         # candidates per batch; None: the population split over the workers
    algorithm: str = "nsga2"         # one of weld_robot.optimisation.algorithms.ALGORITHMS

    def __post_init__(self) -> None:
        check_algorithm(self.algorithm)

    def key(self) -> dict:
        """What a checkpoint must match to be resumed: the settings and the problem's identity."""
        return {"pop": self.pop, "seed": self.seed, "gen": self.gen, "algorithm": self.algorithm,
                "problem": self.problem.identity()}


def check_resumable(state: dict, run: RunSettings, ckpt: Path) -> None:
    """ValueError saying what differs when the checkpoint is of another run."""
    if "blocks" not in state or "problem" not in state.get("key", {}):
        raise ValueError(f"{ckpt} was written by an older version of weld_robot; use another --out or delete it")
    theirs, mine = state["key"], run.key()
    diff = [f"{k} = {theirs[k]} there, {mine[k]} here" for k in ("pop", "seed", "gen", "algorithm") if theirs[k] != mine[k]]
    diff += same_problem(theirs["problem"], mine["problem"])
    if diff:
        raise ValueError(f"{ckpt} is another run: " + "; ".join(diff) + "; use another --out, or the same settings to resume")


def precheck_checkpoint(out_dir: str | Path, settings: dict, problem: dict) -> None:
    """Before any work: ValueError saying what differs when ``out_dir`` holds a checkpoint of
    another run, on what is known before the problem is prepared (``settings``: pop, seed, gen,
    algorithm; ``problem``: some of :meth:`ProblemConfig.identity`'s fields, e.g. the scenario's
    digest, the law, the vibration objective).  The full check follows when the run starts."""
    ckpt = Path(out_dir) / "checkpoint.pkl"
    if not ckpt.is_file():
        return
    try:
        state = pickle.loads(ckpt.read_bytes())
    except Exception:                                    # unreadable: the run's own check reports it
        return
    if "blocks" not in state or "problem" not in state.get("key", {}):
        raise ValueError(f"{ckpt} was written by an older version of weld_robot; use another --out or delete it")
    theirs = state["key"]
    diff = [f"{k} = {theirs[k]} there, {v} here" for k, v in settings.items() if theirs.get(k) != v]
    diff += same_problem({k: theirs["problem"].get(k) for k in problem}, problem)
    if diff:
        raise ValueError(f"{ckpt} is another run: " + "; ".join(diff) + "; use another --out, or the same settings to resume")


def evaluation_rows(block: dict) -> list[dict]:
    """One dict per individual (generation, X, F, G, status) of a generation's block of arrays."""
    extra = block.get("path_error")
    extra = [None] * len(block["X"]) if extra is None else extra
    return [{"generation": block["generation"], "X": x, "F": f, "G": g, "status": st, "path_error": e}
            for x, f, g, st, e in zip(block["X"], block["F"], block["G"], block["status"], extra)]


def run_optimisation(run: RunSettings, out_dir: str | Path, log: Callable[[str], None] = print,
                     on_generation: Callable[[dict], None] | None = None) -> dict:
    """Run (or resume) the optimisation in ``out_dir`` (``checkpoint.pkl``) with the run's
    algorithm (NSGA-II by default).

    ``on_generation(state)`` is called after each generation's checkpoint, with ``history``
    (one row per generation), ``evaluations`` (every individual evaluated, with the generation
    that evaluated it), ``frame`` and ``pop`` (the surviving population).  Returns the final
    front's arrays, the history, the evaluations and the frame.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt = out_dir / "checkpoint.pkl"
    state = pickle.loads(ckpt.read_bytes()) if ckpt.exists() else None
    if state is not None:
        check_resumable(state, run, ckpt)              # refused before any worker starts
    key = run.key()
    with BatchRunner(run.problem, run.workers, run.scheduler, run.batch) as runner:
        problem = WeldTrajectoryProblem(run.problem, runner)
        if state is not None:
            algorithm, history, blocks, frame = (state[k] for k in ("algorithm", "history", "blocks", "frame"))
            evaluations = [row for block in blocks for row in evaluation_rows(block)]
            algorithm.problem = problem
            algorithm.evaluator.n_eval = state["n_eval"]
            log(f"resuming after generation {algorithm.n_gen - 1} ({state['n_eval']} evaluations) in {out_dir}")
        else:
            frame = objective_frame(runner, run.problem)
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
            G = pop.get("G")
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
                           "status": [str(st) if st else "ok" for st in off.get("status")],
                           "path_error": off.get("path_error")})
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
