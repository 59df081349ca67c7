"""A weld program on the 6R test arm: the timeline adds up, the commanded joints are continuous
from motion to motion, and the exported samples, as a controller interpolates them (cubic and
quintic Hermite), follow the program and hold the joint limits; the export read back for a
check is the program, weld by weld."""
from pathlib import Path

import numpy as np
import pytest
from pydrake.trajectories import PiecewisePolynomial
from scipy.interpolate import BPoly

from weld_robot.scenario import load_scenario, with_overrides
from weld_robot.studies.program import program_study
from weld_robot.reports.program import write_program
from weld_robot.studies.program_check import check_program, read_program
from weld_robot.studies.program_export import joint_motion, program_export
from weld_robot.studies.program_summary import program_summary

SIX_R = Path(__file__).resolve().parents[2] / "models" / "six_r_program.yaml"


@pytest.fixture(scope="module")
def study():
    return program_study(load_scenario(SIX_R), families=("ruckig", "zvd_double_s"))


def test_the_cycle_is_the_sum_of_its_parts(study):
    r = study.chosen
    t = r.timeline
    for a, b in zip(t, t[1:]):
        assert b["start_s"] == pytest.approx(a["start_s"] + a["duration_s"], abs=1e-12)
    assert r.cycle_s == pytest.approx(sum(e["duration_s"] for e in t), rel=1e-12)
    assert r.cycle_s == pytest.approx(t[-1]["start_s"] + t[-1]["duration_s"], rel=1e-12)
    kinds = [e["kind"] for e in t]
    assert kinds[0] == kinds[-1] == "air" and kinds.count("weld") == 2 and kinds.count("settle") == 2
    assert r.energy_J == pytest.approx(sum(m.energy_J for m in r.moves), rel=1e-12)
    welds = [e for e in t if e["kind"] == "weld"]
    for e, w in zip(welds, study.program.welds):       # a weld lasts its seam at travel speed, and the ramps
        assert e["duration_s"] >= w.weld.length / w.spec.travel_speed
        assert e["duration_s"] < w.weld.length / w.spec.travel_speed + 1.0
    dwell = [e["duration_s"] for e in t if e["kind"] == "dwell"]
    assert dwell == [0.0, 0.0, 0.2, 0.3]


def test_the_path_error_over_a_weld_and_its_parts(study):
    """Over the weld's whole motion the weld's own error is no smaller than over its constant-speed
    phase (a superset of it), and the ringing left at arc on, which the arc-on error bounds over
    the first period and which then decays, moves the maximum by at most about that much."""
    for a, f in zip(study.chosen.arc_starts, study.fixed):
        assert a.own_mm >= f.weld.path_error["path_error_max_mm"] * (1 - 1e-9)
        assert abs(a.path_error_mm - a.own_mm) <= 1.05 * a.arc_on_mm + 1e-9


def test_the_baseline_waits_for_ruckig(study):
    for cs in study.choices:
        assert cs[0].name == "ruckig"
        assert cs[0].result.feasible
    assert all(m.law == "ruckig" for m in study.baseline.moves if m.kind == "air")
    reach = lambda r: sum(e["duration_s"] for e in r.timeline if e["kind"] in ("air", "settle"))
    assert reach(study.chosen) <= reach(study.baseline) + 1e-12          # best: never worse than the baseline


def test_the_commanded_joints_join_from_motion_to_motion(study):
    r = study.chosen
    cuts = np.array([e["start_s"] for e in r.timeline[1:]])
    eps = 1e-7                        # s either side: q moves by qd eps, qd by qdd eps, qdd by the jerk eps
    before = joint_motion(study.program, study.air_plans, r, cuts - eps)
    after = joint_motion(study.program, study.air_plans, r, cuts + eps)
    for x, y, tol in zip(before, after, (1e-9, 1e-6, 1e-4)):
        assert np.abs(x - y).max() < tol
    q0, qd0, _ = joint_motion(study.program, study.air_plans, r, [0.0, r.cycle_s + 1.0])
    assert np.allclose(q0, study.program.home, atol=1e-9) and np.allclose(qd0, 0.0, atol=1e-9)


def test_exported_samples_as_a_controller_interpolates_them(study):
    """At 100 Hz: the cubic Hermite through (q, qd) and the quintic through (q, qd, qdd), checked
    densely (ten points between samples) against the program's own q(t), and their rates and
    accelerations against the joint limits.  The positions within 10 and 1 urad: at a metre's reach
    1 % and 0.1 % of the arc-on tolerance (0.1 mm)."""
    r, program = study.chosen, study.program
    export = program_export(program, study.air_plans, r, 100.0)
    samples = export["samples"]
    assert export["summary"]["within_limits_as_interpolated"]
    t, q, qd, qdd = samples["t"], samples["q"], samples["qd"], samples["qdd"]
    assert t[-1] >= r.cycle_s and len(samples["names"]) == 6
    dense = np.linspace(0.0, t[-1], 10 * (len(t) - 1) + 1)
    exact, exact_d, _ = joint_motion(program, study.air_plans, r, dense)
    cubic = PiecewisePolynomial.CubicHermite(t, q.T, qd.T)
    quintic = BPoly.from_derivatives(t, np.stack([q, qd, qdd], axis=1))
    lim = program.task.limits
    for name, pos, vel, acc, tol in (
            ("cubic", np.array([cubic.value(x)[:, 0] for x in dense]),
             np.array([cubic.EvalDerivative(x, 1)[:, 0] for x in dense]),
             np.array([cubic.EvalDerivative(x, 2)[:, 0] for x in dense]), 1e-5),
            ("quintic", quintic(dense), quintic(dense, 1), quintic(dense, 2), 1e-6)):
        assert np.abs(pos - exact).max() < tol, name
        assert np.all(np.abs(vel) <= lim.velocity * (1 + 1e-6)), name
        assert np.all(np.abs(acc) <= lim.acceleration * (1 + 1e-6)), name     # the air moves' headroom covers the overshoot
    assert np.abs(quintic(dense, 1) - exact_d).max() < 1e-4


def test_the_export_read_back_weld_by_weld_and_checked(study, tmp_path):
    """trajectory.csv and seam.csv read back per weld: the samples are the program's q(t) from each
    weld's air move (at rest) to its end, s runs 0 -> the seam's length over the weld and the
    seam points are the scenario's seam there; the quick check on the same scenario puts every
    arc on within its tolerance, and refuses a scenario whose seam moved."""
    program, r = study.program, study.chosen
    export = program_export(program, study.air_plans, r, 100.0)
    write_program(program_summary(study, export["summary"]), r, study.baseline, export, tmp_path)
    meta, welds = read_program(tmp_path)
    assert len(welds) == len(program.welds) == len(meta["export"]["welds"])
    for w, samples, window in zip(program.welds, welds, meta["export"]["welds"]):
        t0 = window["air_move_start_s"]
        start = np.ceil(t0 * 100.0 - 1e-9) / 100.0
        assert samples.start_s == pytest.approx(start, abs=1e-12)
        assert samples.start_s + samples.weld_window[0] == pytest.approx(window["arc_on_s"], abs=1e-9)
        q, qd, _ = joint_motion(program, study.air_plans, r, samples.t + start)
        assert np.abs(samples.q - q).max() < 1e-9 and np.abs(samples.qd - qd).max() < 1e-9
        assert np.abs(samples.qd[0]).max() < 1e-3                       # the air move starts at rest
        inside = (samples.t >= samples.weld_window[0]) & (samples.t <= samples.weld_window[1])
        assert samples.s[~inside & (samples.t < samples.weld_window[0])].max() == 0.0
        assert np.all(np.diff(samples.s[inside]) >= 0) and samples.s[-1] == pytest.approx(w.weld.length, rel=1e-9)
        assert np.abs(samples.seam_points - w.weld.seam.position(samples.s)).max() < 1e-9
    result = check_program(program.scenario, tmp_path, "quick")
    assert result["every_arc_within_tolerance"] and result["feasible_under_eq58"]
    assert [w["weld"] for w in result["welds"]] == [1, 2]
    for w, window in zip(result["welds"], meta["export"]["welds"]):     # the times count from segment_start_s
        assert w["segment_start_s"] + w["weld_window_s"][0] == pytest.approx(window["arc_on_s"], abs=1e-9)
    moved = with_overrides(load_scenario(SIX_R), {"program.welds[1].seam.segments[0].line.to": [0.6355, 0.0, 0.36]})
    with pytest.raises(ValueError, match="seam is not the plan's"):
        check_program(moved, tmp_path, "quick")
