"""The program's optimisation problem: its variables, its batch scoring against the program's own
evaluation, and a run that checkpoints and refuses another run's checkpoint."""
from pathlib import Path

import numpy as np
import pytest

from weld_robot.evaluation.air_laws import HEADROOM, torque_scale
from weld_robot.optimisation.program_problem import (PROGRAM_FAMILIES, WORKER_STEPPING, ProgramProblem,
                                                     evaluate_program_rows, prepare_program_problem)
from weld_robot.scenario import load_scenario
from weld_robot.studies.program import program_study, program_with

SIX_R = Path(__file__).resolve().parents[2] / "models" / "six_r_program.yaml"


@pytest.fixture(scope="module")
def setup():
    study = program_study(load_scenario(SIX_R), families=("ruckig",))
    return study, prepare_program_problem(study.program.scenario, program=study.program)


def test_variables_decode_to_laws_and_fractions():
    problem = ProgramProblem(load_scenario(SIX_R), PROGRAM_FAMILIES, 0.05, WORKER_STEPPING,
                             tuple((np.zeros(6), np.ones(6)) for _ in range(3)), np.full(6, 100.0), (), 0.0, 0.0, True)
    lo, hi = problem.bounds()
    assert lo.shape == hi.shape == (4 * problem.moves,) and np.all(lo < hi)
    x = np.tile([1.7, 0.5, 0.6, 0.7], problem.moves)
    x[-4] = hi[-4]
    decoded = problem.decode(x)
    assert decoded[0] == (problem.families[1], (0.5, 0.6, 0.7)) and decoded[-1][0] == problem.families[-1]


@pytest.mark.slow
def test_rows_score_as_the_program_evaluates(setup):
    """A row of Ruckig's moves at each move's torque-holding limits scores the cycle time and the
    energy of the same program evaluated on its own (the welds' parts carried once, the air moves
    added: the 6R arm settles without a wait, so the stepping does not enter), and Eq 58 holds."""
    study, problem = setup
    scales = [torque_scale(plan, problem.jerk) for plan in study.air_plans]
    x = np.concatenate([[0.0, *s] for s in scales])
    fast = np.concatenate([[0.0, 1.0, 1.0, 1.0]] * problem.moves)      # at every joint limit
    row, too_fast = evaluate_program_rows(problem, np.vstack([x, fast]))
    result = program_with(study, problem.decode(x))
    assert row["status"] == "ok" and np.all(row["G"] <= 1e-9)
    assert row["F"][0] == pytest.approx(result.cycle_s, rel=1e-9)
    assert row["F"][1] == pytest.approx(result.energy_J, rel=1e-9)
    assert row["F"][2] == pytest.approx(result.worst_arc_on_mm, abs=1e-4)
    # the 6R arm's drives hold their torques at its joint limits: the acceleration binds there, at
    # the air moves' share of its limit
    assert too_fast["status"] == "ok" and too_fast["G"][2] == pytest.approx(HEADROOM - 1.0, abs=1e-9)
    assert too_fast["F"][0] <= row["F"][0] + 1e-9


@pytest.mark.slow
def test_a_run_checkpoints_and_refuses_another(setup, tmp_path):
    from weld_robot.optimisation.program_run import ProgramRunSettings, run_program_optimisation
    _, problem = setup
    res = run_program_optimisation(ProgramRunSettings(problem, pop=6, gen=2, workers=1), tmp_path, log=lambda s: None)
    assert (tmp_path / "checkpoint.pkl").is_file() and res["n_eval"] == 12 and len(res["history"]) == 2
    with pytest.raises(ValueError, match="is another run: pop = 6 there, 8 here"):
        run_program_optimisation(ProgramRunSettings(problem, pop=8, gen=2, workers=1), tmp_path, log=lambda s: None)
