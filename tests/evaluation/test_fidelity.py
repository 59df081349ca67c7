"""The fast diagram against the reference diagram, and against a halved step."""
import numpy as np
import pytest

from weld_robot.evaluation.evaluator import CandidateEvaluator, EvaluatorSettings

CORNERS = [(0.035, 0.036, 0.016), (0.0445, 0.0376, 0.0454), (0.0281, 0.0157, 0.0136)]


def test_halving_the_step_changes_every_objective_by_less_than_1_percent(evaluator):
    coarse = evaluator                                                   # the default step
    st = coarse.settings
    fine = CandidateEvaluator(settings=EvaluatorSettings(flex_step=st.flex_step / 2, log_every=2 * st.log_every))
    a = coarse.evaluate_batch([coarse.law("double_s", *x) for x in CORNERS])
    b = fine.evaluate_batch([fine.law("double_s", *x) for x in CORNERS])
    for (ma, _), (mb, _) in zip(a, b):
        for key in ("Ob1_s", "Ob2_J", "Ob3_mm"):
            assert ma[key] == pytest.approx(mb[key], rel=0.01), key


@pytest.mark.slow
def test_fast_diagrams_match_the_reference_diagram(evaluator):
    """The experiments' and the optimiser's diagrams against the full one (CLIK, plant, 132-DOF
    structure re-assembled every step, Newmark 0.5 ms), at schemes B and A.  The experiments'
    diagram holds the tolerances README.md states (energy 1e-4, Eq 57 0.5 %, residual 15 %, peak
    motor torque 1e-3); the optimiser's, the guard's 1 % on the objectives."""
    from weld_robot.evaluation.fidelity import OPTIMISATION
    ev, opt = evaluator, evaluator.with_settings(OPTIMISATION)
    for x in CORNERS[:2]:
        law = ev.law("double_s", *x)
        ref, _ = ev.evaluate(law, reference=True)
        (fast, _), (quick, _) = ev.evaluate_batch([law]) + opt.evaluate_batch([law])
        assert fast["Ob1_s"] == ref["Ob1_s"] == quick["Ob1_s"]
        assert fast["Ob2_J"] == pytest.approx(ref["Ob2_J"], rel=1e-4)
        assert fast["Ob3_mm"] == pytest.approx(ref["Ob3_mm"], rel=0.005)
        assert fast["residual_rms_mm"] == pytest.approx(ref["residual_rms_mm"], rel=0.15)
        np.testing.assert_allclose(fast["peak_motor_torque_Nm"], ref["peak_motor_torque_Nm"], rtol=1e-3)
        assert quick["Ob2_J"] == pytest.approx(ref["Ob2_J"], rel=0.01)
        assert quick["Ob3_mm"] == pytest.approx(ref["Ob3_mm"], rel=0.01)


def test_the_guard_chooses_the_optimisers_settings_for_the_papers_problem():
    """OPTIMISATION is what the step-halving guard and the reduced-versus-full check choose for
    the paper's problem (Eq 57 at the bounds' corners), and what they measured is within 0.5 %."""
    from weld_robot.evaluation.fidelity import OPTIMISATION, settings_for
    from weld_robot.optimisation.problem import ProblemSpec
    chosen, measured = settings_for(ProblemSpec())
    assert chosen == OPTIMISATION
    assert measured and all(0 <= change <= 0.005 for change in measured.values())


def test_the_guard_never_tries_a_step_that_would_alias_the_first_mode(evaluator):
    """Whatever step it starts from, the guard first halves it to sample the structure's first
    mode above its Nyquist rate all along the path (two samples per shortest period): for the
    paper's structure (f_1 up to 6.1 Hz) from 80 ms; for one four times as stiff (f_1 times 2)
    from 40 ms (at 80 ms it would sample that mode once per period or less)."""
    from weld_robot.evaluation.fidelity import choose_settings, nyquist_step
    laws = [evaluator.law("double_s", *x) for x in CORNERS[1:]]
    f1 = evaluator.tables.flex.frequencies_hz[:, 0].max()
    assert 5 < f1 < 7                                       # README: f_1 6.1 -> 5.2 Hz along the arc
    assert nyquist_step(evaluator) == pytest.approx(1 / (2 * f1), rel=1e-12)
    for ev, first in ((evaluator, "halving 80 ms"), (evaluator.with_stiffness_scaled(4.0), "halving 40 ms")):
        chosen, measured = choose_settings(ev, laws, start=0.32)
        assert next(iter(measured)) == first
        assert chosen.flex_step <= nyquist_step(ev)
