"""Smoke tests of simulate_candidate.py: Table 6's durations, one candidate, the quintic's scaling, bad input."""
import json

import pytest
from experiment_helpers import run
from weld_robot.trajectory.families import LAWS


@pytest.mark.parametrize("limits, paper_T", [(("0.044", "0.037", "0.045"), 8.629), (("0.035", "0.036", "0.016"), 11.281),
                                             (("0.029", "0.016", "0.014"), 13.065)])
def test_the_paper_length_task_gives_table6_durations(tmp_path, limits, paper_T):
    v, a, j = limits
    r = run("simulate_candidate.py", "--task", "paper-length", "--vmax", v, "--amax", a, "--jmax", j, "--out", "c",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "c" / "candidate.json").read_text())
    assert c["arc_length_m"] == pytest.approx(0.2913, abs=1e-4)
    assert c["Ob1_s"] == pytest.approx(paper_T, rel=0.006)


def test_simulate_candidate(tmp_path):
    r = run("simulate_candidate.py", "--vmax", "0.044", "--amax", "0.037", "--jmax", "0.045", "--out", "c", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "c" / "candidate.json").read_text())
    for key in ("Ob1_s", "Ob2_J", "Ob3_mm", "rms_components", "constraints", "residual_rms_mm",
                "residual_peak_mm", "peak_motor_torque_Nm", "feasible"):
        assert key in c
    assert set(c["constraints"]) == {"position", "speed", "acceleration", "torque"}
    assert c["Ob1_s"] == pytest.approx(6.729, abs=1e-3)     # Table 6's A limits on our arc
    for f in ("joints.png", "torch_vibration.png"):
        assert (tmp_path / "c" / f).stat().st_size > 10_000


def test_quintic_vibration_scales_as_the_inverse_square_of_its_duration(tmp_path, paper_plan):
    """--duration reaches the law (the command's quintic lasts it); in this quasi-static regime
    Eq 57 follows the path acceleration, which for a quintic scales as 1/T^2 (9 s against 11 s:
    (11/9)^2 = 1.49)."""
    from weld_robot.evaluation.plan import law_on
    from weld_robot.evaluation.simulate import evaluate
    q = run("simulate_candidate.py", "--law", "quintic", "--duration", "9", "--out", "9", cwd=tmp_path)
    assert q.returncode == 0, q.stderr
    assert json.loads((tmp_path / "9" / "candidate.json").read_text())["Ob1_s"] == pytest.approx(9.0, rel=1e-12)
    (m9, _), (m11, _) = evaluate(paper_plan, [law_on(paper_plan, "quintic", duration=T) for T in (9.0, 11.0)])
    assert m9.Ob3_mm / m11.Ob3_mm == pytest.approx((11 / 9) ** 2, rel=0.05)


@pytest.mark.parametrize("args, message", [
    (["--vmax", "fast"], "simulate_candidate: argument --vmax: 'fast' is not a number"),
    (["--amax", "0"], "simulate_candidate: argument --amax: 0 must be a finite number > 0"),
    (["--law", "cubic"], "simulate_candidate: argument --law: 'cubic' does not exist; choose one of " + ", ".join(LAWS)),
])
def test_simulate_candidate_bad_input(tmp_path, args, message):
    r = run("simulate_candidate.py", *args, "--out", "c", cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip() == message
    assert "Traceback" not in r.stderr
