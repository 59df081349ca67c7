"""The export refuses samples that a controller's interpolation would take beyond Eq 58's limits:
the joint rates stepped by 8e-3 rad/s at one instant while the positions and accelerations are
left (what the dynamic compensation's feed-forward did at a dual-S's jerk switches), on the 6R
test arm: refused, naming the interpolation, the joint and the time; allowed, marked."""
import pytest

from cli_helpers import SIX_R
from weld_robot.scenario import load_scenario
from weld_robot.studies import export


def test_samples_whose_interpolation_breaks_the_limits_are_refused(monkeypatch):
    plain = export.joint_samples

    def stepped(commanded, d):
        q, qd, qdd = plain(commanded, d)
        qd = qd.copy()
        qd[len(qd) // 2:, 1] += 8e-3
        return q, qd, qdd

    monkeypatch.setattr(export, "joint_samples", stepped)
    scenario = load_scenario(SIX_R)
    with pytest.raises(ValueError, match=r"as a controller interpolates it breaks Eq 58's limits: the (quintic|cubic) "
                                         r"interpolation's joint 2 acceleration reaches .* at t = "):
        export.export_plan(scenario, "double_s", (0.05, 0.1, 0.3), 250.0)
    x = export.export_plan(scenario, "double_s", (0.05, 0.1, 0.3), 250.0, allow_infeasible=True)
    p = x["plan"]
    assert p["feasible_under_eq58"] and not p["within_limits_as_interpolated"]
    assert max(p["interpolation"]["quintic"]["acceleration_over_limit"]) > 1.0
    assert p["interpolation"]["sample_consistency"]["acceleration_over_limit"][1] == pytest.approx(
        8e-3 / (2 / 250.0) / 5.0, rel=0.05)
