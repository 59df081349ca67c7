"""The paper_plan: scheme B through the experiment a user runs, and batches."""
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from weld_robot.evaluation.plan import law_on, restep
from weld_robot.evaluation.simulate import evaluate

def test_scheme_B_through_the_experiment_matches_independent_methods(tmp_path, paper_plan):
    """Scheme B (0.035, 0.036, 0.016) through experiments/simulate_candidate.py: its duration is
    Ruckig's time-optimal jerk-limited profile over the same seam length (the dual-S is
    time-optimal rest to rest), and its Eq 57 the one the experiments' diagram gives in this
    process (tests/evaluation/test_fidelity.py holds that diagram to the full reference diagram,
    slow)."""
    from weld_robot.evaluation.plan import law_on
    from weld_robot.evaluation.simulate import evaluate
    ruckig = pytest.importorskip("ruckig")
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / "simulate_candidate.py"), "--out", "c"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "c" / "candidate.json").read_text())
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [paper_plan.length], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [0.035], [0.036], [0.016]
    traj = ruckig.Trajectory(1)
    ruckig.Ruckig(1).calculate(inp, traj)
    assert c["Ob1_s"] == pytest.approx(traj.duration, rel=1e-7)
    m, _ = evaluate(paper_plan, [law_on(paper_plan, "double_s", 0.035, 0.036, 0.016)])[0]
    assert c["Ob3_mm"] == pytest.approx(m.Ob3_mm, rel=1e-12) and c["Ob2_J"] == pytest.approx(m.Ob2_J, rel=1e-12)
    assert c["feasible"] is m.feasible is True


def test_a_batch_of_five_scores_as_five_single_runs(paper_plan):
    """Five random candidates of different durations in one diagram: every objective and metric
    as in five single-candidate runs, to 1e-9."""
    ev = paper_plan
    rng = np.random.default_rng(11)
    lo, hi = ev.task.bounds[0], ev.task.bounds[1]
    laws = [law_on(ev, "double_s", *x) for x in rng.uniform(lo, hi, size=(5, 3))]
    assert np.ptp([law.duration for law in laws]) > 0.5
    batch = evaluate(ev, laws)
    for law, (m, rec) in zip(laws, batch):
        alone, _ = evaluate(ev, [law])[0]
        assert rec.t[-1] == pytest.approx(law.duration + ev.scenario.simulation.hold, abs=ev.stepping.flex_step * ev.stepping.log_every)
        for key in ("Ob1_s", "Ob2_J", "Ob3_mm", "Ob3_total_mm", "residual_rms_mm", "residual_peak_mm"):
            assert getattr(m, key) == pytest.approx(getattr(alone, key), rel=1e-9), key
        for key, value in alone.constraints.items():
            assert m.constraints[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key


def test_the_energy_and_eq58_do_not_depend_on_the_structures_pieces(paper_plan):
    """A fast candidate (0.18 m/s, 0.8 m/s^2, 8 m/s^3) at 80 and 10 ms pieces: its energy and its
    constraint values are the same to 1e-12 (the drives are sampled on their own, every 40 ms,
    16 times a law piece and at its breakpoints), and its energy is within 1e-3 of the trapezoid
    of the drives read every 10 ms from the simulation's own samples (``drive_step`` 0), which
    80 ms samples miss by more."""
    from weld_robot.evaluation.fidelity import piece_settings
    import dataclasses as dc
    law = law_on(paper_plan, "double_s", 0.18, 0.8, 8.0)
    st = paper_plan.stepping
    coarse, fine = (restep(paper_plan, piece_settings(st, h)) for h in (0.08, 0.01))
    (a, _), = evaluate(coarse, [law])
    (b, _), = evaluate(fine, [law])
    assert a.Ob2_J == pytest.approx(b.Ob2_J, rel=1e-12)
    for key, value in b.constraints.items():
        assert a.constraints[key] == pytest.approx(value, rel=1e-12, abs=1e-12), key
    (sampled, _), = evaluate(restep(fine, dc.replace(fine.stepping, drive_step=0.0)), [law])
    (sampled80, _), = evaluate(restep(coarse, dc.replace(coarse.stepping, drive_step=0.0)), [law])
    assert a.Ob2_J == pytest.approx(sampled.Ob2_J, rel=1e-3)
    assert abs(sampled80.Ob2_J / a.Ob2_J - 1) > abs(sampled.Ob2_J / a.Ob2_J - 1)
