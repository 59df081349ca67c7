"""The fast diagram against the reference diagram, and against a halved step."""
import numpy as np
import pytest

from weld_robot.evaluation.plan import law_at, law_on, restep, with_stiffness_scaled
from weld_robot.evaluation.simulate import evaluate

CORNERS = [(0.035, 0.036, 0.016), (0.0445, 0.0376, 0.0454), (0.0281, 0.0157, 0.0136)]


def test_halving_the_step_changes_every_objective_by_less_than_1_percent(paper_plan):
    from weld_robot.evaluation.fidelity import piece_settings
    coarse = paper_plan                                                   # the default pieces
    st = coarse.stepping
    fine = restep(coarse, piece_settings(st, st.flex_step / st.samples / 2))
    a = evaluate(coarse, [law_on(coarse, "double_s", *x) for x in CORNERS])
    b = evaluate(fine, [law_on(fine, "double_s", *x) for x in CORNERS])
    for (ma, _), (mb, _) in zip(a, b):
        for key in ("Ob1_s", "Ob2_J", "Ob3_mm"):
            assert getattr(ma, key) == pytest.approx(getattr(mb, key), rel=0.01), key


@pytest.mark.slow
def test_fast_diagrams_match_the_reference_diagram(paper_plan):
    """The experiments' and the optimiser's diagrams against the full one (CLIK, plant, 132-DOF
    structure re-assembled every step, Newmark 0.5 ms), at schemes B and A.  The experiments'
    diagram holds energy to 1e-4, Eq 57 to 0.5 %, the residual to 15 % and the peak motor torques
    to 1e-3; the optimiser's, the guard's 1 % on the objectives.  Not the cruise: at these
    corners it is nanometres, and the reference's is its own time discretisation's (docs/results.md,
    "One servo"); the next test holds it where the arm rings."""
    from conftest import QUICK
    ev, opt = paper_plan, restep(paper_plan, QUICK)
    for x in CORNERS[:2]:
        law = law_on(ev, "double_s", *x)
        ref, _ = evaluate(ev, [law], reference=True)[0]
        (fast, _), (quick, _) = evaluate(ev, [law]) + evaluate(opt, [law])
        assert fast.Ob1_s == ref.Ob1_s == quick.Ob1_s
        assert fast.Ob2_J == pytest.approx(ref.Ob2_J, rel=1e-4)
        assert fast.Ob3_mm == pytest.approx(ref.Ob3_mm, rel=0.005)
        assert fast.residual_rms_mm == pytest.approx(ref.residual_rms_mm, rel=0.15)
        np.testing.assert_allclose(fast.peak_motor_torque_Nm, ref.peak_motor_torque_Nm, rtol=1e-3)
        assert quick.Ob2_J == pytest.approx(ref.Ob2_J, rel=0.01)
        assert quick.Ob3_mm == pytest.approx(ref.Ob3_mm, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("x", [(0.18, 0.8, 8.0), (0.1, 0.5, 5.0)])
def test_fast_regime_ringing_matches_the_reference_diagram(paper_plan, x):
    """Where the arm rings (compare_laws' fast regime: a cruise above 50 um RMS, a residual above 40 um),
    the cruise, the residual and Eq 57 of the experiments' diagram and of the setting the step
    guard chooses for compare_laws' cruise objective (80 ms pieces, 8 coordinates stepped, the
    RMS integrated over the pieces) are the full reference diagram's within the guard's 1 %,
    energy within 1e-4 (docs/results.md, "One servo", gives the figures)."""
    from weld_robot.studies.compare_laws import FAST
    from weld_robot.optimisation.config import bounds_overrides, prepare_problem
    settings = prepare_problem(vibration="cruise", overrides=bounds_overrides(*FAST)).stepping
    assert settings.ringing and settings.piece == pytest.approx(0.08)
    law = law_on(paper_plan, "double_s", *x)
    ref, _ = evaluate(paper_plan, [law], reference=True)[0]
    assert ref.cruise_vibration_rms_mm > 0.05 and ref.residual_rms_mm > 0.04      # the arm rings
    (fast, _), = evaluate(paper_plan, [law])
    (opt, _), = evaluate(restep(paper_plan, settings), [law])
    for m in (fast, opt):
        assert m.Ob2_J == pytest.approx(ref.Ob2_J, rel=1e-4)
        for key in ("Ob3_mm", "cruise_vibration_rms_mm", "residual_rms_mm"):
            assert getattr(m, key) == pytest.approx(getattr(ref, key), rel=0.01), key


def test_the_guard_chooses_the_optimisers_settings_for_the_papers_problem():
    """The step guard and the reduced-versus-full check choose QUICK (what the tests that run the
    optimiser on the paper's problem take) for it, and what they measured is within 0.5 %."""
    from conftest import QUICK
    from weld_robot.optimisation.config import prepare_problem
    problem = prepare_problem()
    assert problem.stepping == QUICK
    measured = problem.guard["measured_worst_change"]
    assert measured and all(0 <= change <= 0.005 for change in measured.values())


def first_mode_hz(ev, s: float) -> float:
    """The full model's first natural frequency at path position s, from the eigenvalues of its
    first-order state matrix (scipy's general eigensolver; the tables use the symmetric one)."""
    from scipy.linalg import eig
    q = np.array([np.interp(s, ev.tables.rigid.s, ev.tables.rigid.q[:, j]) for j in range(ev.dyn.n)])
    S = ev.flex_model.matrices(q)
    N = S.M.shape[0]
    A = np.block([[np.zeros((N, N)), np.eye(N)], [-np.linalg.solve(S.M, S.K), np.zeros((N, N))]])
    w = np.abs(eig(A, right=False).imag)
    return float(np.min(w[w > 1.0]) / (2 * np.pi))


def test_the_guard_never_tries_a_step_that_would_alias_the_first_mode(paper_plan):
    """Whatever step it starts from, the guard first halves it to sample the structure's first
    mode at least twice a period all along the path: every step it measured samples the first
    mode (from an independent eigensolution at the seam's ends and middle) at 2 or more points
    per period, for the paper's structure and for one four times as stiff (f_1 doubled)."""
    from weld_robot.evaluation.fidelity import choose_settings
    laws = [law_on(paper_plan, "double_s", *x) for x in CORNERS[1:]]
    L = paper_plan.length
    f1 = max(first_mode_hz(paper_plan, s) for s in (0.0, L / 2, L))
    assert 5 < f1 < 7                                       # README: f_1 about 6 Hz along the arc
    for ev, scale in ((paper_plan, 1.0), (with_stiffness_scaled(paper_plan, 4.0), 2.0)):
        _, measured = choose_settings(ev, laws, start=0.32)
        tried = [float(k.split()[1]) * 1e-3 for k in measured if k.startswith("halving")]
        assert tried and all(h * f1 * scale <= 0.5 for h in tried)
        assert 2 * tried[0] * f1 * scale > 0.5            # and it does not halve further than it must


@pytest.mark.parametrize("regime, vibration", [("paper", "cruise"),
                                               pytest.param("paper", "residual", marks=pytest.mark.slow),
                                               pytest.param("fast", "cruise", marks=pytest.mark.slow),
                                               ("fast", "residual")])
def test_the_optimisers_settings_hold_the_ringing_to_one_millisecond_pieces(regime, vibration):
    """At the settings the step guard chooses for each regime's weld-quality objective, six random
    candidates' cruise or residual vibration is that of 1 ms pieces (every default coordinate
    stepped) within 1 % of the largest value among them (the guard's scale for a metric a law can
    drive to zero; benchmarks/bench_stepping.py measures 100 candidates)."""
    import dataclasses as dc
    from weld_robot.evaluation.fidelity import piece_settings
    from weld_robot.studies.compare_laws import FAST
    from weld_robot.optimisation.config import bounds_overrides, prepare_problem
    bounds = {} if regime == "paper" else {"overrides": bounds_overrides(*FAST)}
    problem = prepare_problem(vibration=vibration, **bounds)
    ev = problem.plan()
    fine = restep(ev, dc.replace(piece_settings(problem.stepping, 1e-3), stepped=None))
    x = np.random.default_rng(7).uniform(*problem.bounds(), size=(6, 3))
    laws = [law_at(ev, "double_s", xi) for xi in x]
    key = problem.objectives[2]
    a = np.array([m.value(key) for m, _ in evaluate(ev, laws)])
    b = np.array([m.value(key) for m, _ in evaluate(fine, laws)])
    assert np.abs(a - b).max() <= 0.01 * np.abs(b).max()


def test_eq57_integrated_over_80_ms_pieces_is_the_1_ms_samples(paper_plan):
    """Eq 57 from the exact integrals over 80 ms pieces against the trapezoid of 1 ms samples
    (an independent quadrature of the same structure), for fast candidates where 80 ms samples
    miss it by more: within 0.2 %."""
    import dataclasses as dc
    from weld_robot.evaluation.fidelity import piece_settings
    base = dc.replace(paper_plan.stepping, stepped=8)
    laws = [law_on(paper_plan, "double_s", *x) for x in [(0.18, 0.8, 8.0), (0.4, 4.0, 40.0), (0.05, 0.1, 1.0)]]
    exact = evaluate(restep(paper_plan, dc.replace(piece_settings(base, 0.08), ringing=True)), laws)
    sampled = evaluate(restep(paper_plan, dc.replace(piece_settings(base, 0.08), ringing=False)), laws)
    fine = evaluate(restep(paper_plan, dc.replace(piece_settings(base, 0.001), ringing=False)), laws)
    for (e, _), (s, _), (f, _) in zip(exact, sampled, fine):
        assert e.Ob3_mm == pytest.approx(f.Ob3_mm, rel=0.002)
        assert abs(s.Ob3_mm / f.Ob3_mm - 1) > abs(e.Ob3_mm / f.Ob3_mm - 1)


def test_the_guard_integrates_eq57_exactly_only_where_its_samples_miss_it():
    """For Eq 57 the guard takes 80 ms pieces in both regimes; in the paper's it scores Eq 57 from
    the samples (within 0.5 % of the exact integrals there, and cheaper), in compare_laws' fast
    regime from the exact integrals (its 80 ms samples miss them by more than 0.5 %)."""
    from weld_robot.studies.compare_laws import FAST
    from weld_robot.optimisation.config import bounds_overrides, prepare_problem
    paper, fast = prepare_problem(), prepare_problem(overrides=bounds_overrides(*FAST))
    key = "Eq 57 from the samples against its exact integrals"
    assert paper.stepping.piece == pytest.approx(0.08) and fast.stepping.piece == pytest.approx(0.08)
    assert not paper.stepping.ringing and paper.guard["measured_worst_change"][key] <= 0.005
    assert fast.stepping.ringing and fast.guard["measured_worst_change"][key] > 0.005
