"""The paper robot's program: the air moves' coarse tables and the optimiser's coarse pieces
against fine ones, the structure-aware air moves' cut against Ruckig's and a wait, and an arc
start on the reference diagram.  Slow tests (the paper robot's plans, the reference diagram)."""
import numpy as np
import pytest

from weld_robot.evaluation.air_laws import air_law
from weld_robot.evaluation.moves import joint_move_plan, ringing_after
from weld_robot.evaluation.program_plan import air_tables
from weld_robot.flex.model import FlexModel
from weld_robot.optimisation.program_problem import WORKER_STEPPING
from weld_robot.scenario import PAPER_PROGRAM, SteppingSettings, TableSettings, load_scenario
from weld_robot.task import build_task

pytestmark = pytest.mark.slow


def test_air_tables_and_pieces_against_fine_ones():
    """Home to the first approach, three laws: the ringing at the stop (2 s of it) with the air
    moves' tables (101 and 21 points) and the optimiser's 80 ms pieces against 401 and 41 points
    and 5 ms pieces, within 0.5 um (of a ringing of tenths of a millimetre)."""
    s = load_scenario(PAPER_PROGRAM)
    task = build_task(s)
    model = FlexModel(task.dyn, task.structure)
    q_a, q_b = np.array(s.program.home), np.array([-0.245, 1.1295, -0.0848, 0.0, -1.044, -0.245])
    jerk = np.array(s.limits.jerk)
    t = np.linspace(0.0, 2.0, 2001)
    out = []
    for tables, stepping in ((TableSettings(grid=401, flex_grid=41), SteppingSettings(flex_step=0.32, samples=64)),
                             (air_tables(10), SteppingSettings(flex_step=0.32, samples=64)),
                             (air_tables(10), WORKER_STEPPING)):
        plan = joint_move_plan(task, model, q_a, q_b, tables, stepping)
        laws = [air_law(plan, n, (0.355, 1.0, 1.0), jerk) for n in ("ruckig", "synced_double_s", "zv_double_s")]
        out.append(ringing_after(plan, laws).at(t))
    assert np.linalg.norm(out[0], axis=2).max() > 1e-4
    for coarse in out[1:]:
        assert np.linalg.norm(coarse - out[0], axis=2).max() < 5e-7


@pytest.fixture(scope="module")
def study():
    from weld_robot.studies.program import program_study
    return program_study(load_scenario(PAPER_PROGRAM))


def test_structure_aware_air_moves_cut_the_time_to_a_settled_torch(study):
    """The target: at least 30 % less air-move-plus-settle time than Ruckig's moves and a wait at
    the same joint limits, both holding Eq 58, every arc start within its tolerance."""
    from weld_robot.studies.program import comparison
    c = comparison(study)
    assert c["to_weld_starts"]["cut"] >= 0.30
    for result in (study.chosen, study.baseline):
        assert result.feasible and result.within_tolerance
    assert study.chosen.cycle_s < study.baseline.cycle_s


def test_an_arc_start_on_the_reference_diagram(study):
    """Weld 2 (the paper's arc) after the chosen air move: the reference diagram's arc-on error
    within 10 % of the fast diagram's."""
    from weld_robot.studies.program_reference import reference_arc_start
    r = reference_arc_start(study, study.chosen, 1)
    assert r["within_10_percent"], r
