"""The commands' jobs that join a computation to the files it writes as it goes: an
optimisation run with its per-generation files, and its outputs once it ends."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import objective_names
from weld_robot.evaluation.plan import Plan
from weld_robot.optimisation.run import RunSettings, run_optimisation
from weld_robot.reports.files import write_json
from weld_robot.reports.optimisation import (GenerationWriter, frame_record, variable_names, write_optimisation_outputs,
                                             write_pareto)
from weld_robot.studies.schemes import scheme_summaries


def optimise(run: RunSettings, out_dir: str | Path, log=print) -> dict:
    """Run (or resume) the optimisation (NSGA-II, or the run's algorithm) writing history.csv and
    evaluations.csv after every generation, and frame.json."""
    out_dir = Path(out_dir)
    variables = variable_names(run.problem.law)
    objectives = run.problem.objectives
    res = run_optimisation(run, out_dir, log=log, on_generation=GenerationWriter(out_dir, variables, objectives))
    write_json(frame_record(res["frame"], objectives), out_dir / "frame.json")
    return res


def optimisation_outputs(res: dict, plan: Plan, out_dir: str | Path, law: str = "double_s", vibration: str = "eq57",
                         overlay: np.ndarray | None = None) -> dict:
    """pareto.csv, then the schemes evaluated on ``plan`` (schemes.json), fig11_pareto.png and
    hypervolume.png; returns schemes.json's content.  RuntimeError when no point is feasible
    (pareto.csv is written)."""
    out_dir = Path(out_dir)
    write_pareto(res, out_dir / "pareto.csv", variable_names(law), objective_names(vibration))
    idx, schemes = scheme_summaries(res, plan, law)
    write_optimisation_outputs(res, schemes, idx, out_dir, vibration, overlay)
    return schemes
