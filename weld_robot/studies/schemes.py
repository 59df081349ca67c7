"""The schemes of a front (paper Sec 5.2, Table 6): A the least time, B the least vibration, C
the least energy among its feasible points, each evaluated again on the experiments' plan for
every metric schemes.json reports beside Table 6."""
from __future__ import annotations

import numpy as np

from weld_robot import paper
from weld_robot.evaluation.plan import Plan, law_at
from weld_robot.evaluation.simulate import evaluate
from weld_robot.optimisation.schemes import pick_schemes
from weld_robot.studies.candidate import candidate_summary
from weld_robot.trajectory.families import family


def scheme_summaries(res: dict, plan: Plan, law: str = "double_s") -> tuple[dict[str, int], dict]:
    """The schemes' rows of ``res`` (the front: X, F, G) and what schemes.json holds for each: the
    variables, candidate.json's content and Table 6's row.  RuntimeError, naming the least
    violating candidate's binding constraint, when no point of the front is feasible."""
    if not np.any(np.all(res["G"] <= 0, axis=1)):
        i = int(np.argmin(res["G"].max(axis=1)))
        m, _ = evaluate(plan, [law_at(plan, law, res["X"][i])])[0]
        raise RuntimeError(f"no feasible candidate among the {len(res['F'])} of the front; the least violating, "
                           f"x = {np.round(res['X'][i], 6).tolist()}, breaks Eq 58: {m.binding()}")
    idx = pick_schemes(res)
    schemes = {}
    for name, i in idx.items():
        x = res["X"][i]
        the_law = law_at(plan, law, x)
        m, _ = evaluate(plan, [the_law])[0]
        limits = family(law).named(x)
        schemes[name] = (limits | candidate_summary(plan, the_law, m) | {"paper": paper.TABLE6[name]}
                         | {"scenario": scenario_identity(plan.task.scenario)})
    return idx, schemes


def scenario_identity(scenario) -> dict:
    """What a scheme records of the scenario it was optimised on: the file and the sha256 of it and
    of every file it names (its overrides left out: a scheme is for the scenario's robot and seam)."""
    import dataclasses as dc
    return {"file": scenario.source, "sha256": dc.replace(scenario, overrides="").digest()}
