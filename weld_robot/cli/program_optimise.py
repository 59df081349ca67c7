"""The program command's optimisation: NSGA-II over the air moves' laws and limits, its files as
each generation ends, and the front's chosen program evaluated again on the command's plans."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def chosen_row(res: dict, problem) -> int | None:
    """The front's point with the least cycle time that holds Eq 58 with every arc within its
    tolerance (None: no such point)."""
    tol = min(a.tolerance_mm for a in problem.arcs)
    ok = [i for i, (f, g) in enumerate(zip(res["F"], res["G"])) if np.all(g <= 0) and f[2] <= tol]
    return min(ok, key=lambda i: res["F"][i][0]) if ok else None


def optimise_program(study, args, out_dir: Path) -> dict:
    """Run (or resume) the optimisation into ``out_dir``: front.csv, history.csv, chosen.json."""
    from weld_robot.optimisation.program_problem import prepare_program_problem
    from weld_robot.optimisation.program_run import ProgramRunSettings, run_program_optimisation
    from weld_robot.reports.program_optimisation import write_chosen, write_front, write_history
    from weld_robot.studies.program import program_with
    from weld_robot.studies.program_summary import result_summary
    out_dir = Path(out_dir)
    problem = prepare_program_problem(study.program.scenario, program=study.program, air_plans=study.air_plans)
    run = ProgramRunSettings(problem, pop=args.pop, gen=args.gen, seed=args.seed, workers=args.workers)
    res = run_program_optimisation(run, out_dir, on_generation=lambda st: write_history(st["history"], out_dir / "history.csv"))
    write_front(res, problem, out_dir / "front.csv")
    i = chosen_row(res, problem)
    chosen = {"pop": args.pop, "gen": args.gen, "seed": args.seed, "evaluations": res["n_eval"],
              "objectives": list(("cycle_s", "energy_J", "worst_arc_on_mm"))}
    if i is None:
        chosen["chosen"] = None
        chosen["why"] = "no point of the front holds Eq 58 with every arc within its tolerance"
    else:
        choices = problem.decode(res["X"][i])
        result = program_with(study, choices)
        chosen["chosen"] = {"air_moves": [{"law": n, "scale": list(s)} for n, s in choices],
                            "objectives_on_the_workers_stepping": list(map(float, res["F"][i])),
                            "evaluated_again": result_summary(result)}
        print(f"optimised: cycle {result.cycle_s:.3f} s (the front's {res['F'][i][0]:.3f} s on the workers' stepping), "
              f"energy {result.energy_J:.1f} J, worst arc-on error {result.worst_arc_on_mm:.4f} mm, "
              + ("feasible under Eq 58" if result.feasible else "INFEASIBLE under Eq 58"))
    write_chosen(chosen, out_dir / "chosen.json")
    return chosen
