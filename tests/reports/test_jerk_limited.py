"""The jerk-limited comparison's files and summary.md's bullet, from a result of the study's shape
(its numbers made up: the study's own tests are in tests/studies)."""
import json

from weld_robot.reports.jerk_limited import write_jerk
from weld_robot.reports.summary import _jerk_limited


def _row(T: float, faster: float) -> dict:
    return {"duration_s": T, "cruise_vibration_rms_mm": 0.01, "residual_rms_mm": 0.1, "worst_cruise_mm": 0.02,
            "worst_residual_mm": 0.2, "faster_than_double_s": faster, "feasible": True,
            "worst_cruise_over_double_s_nominal": 1.0, "worst_residual_over_double_s_nominal": 1.0}


RESULT = {"time_optimal_bound": {"duration_s": 1.0, "binding": [], "peak_speed_m_s": 0.2},
          "points": [{"j_max": j, "band": 0.1, "lower_bound_s": 1.1, "laws": {
              "double_s": _row(1.3, 0.0), "jerk_limited": _row(1.25, 0.04), "robust_jerk_limited": _row(1.3, 0.0)}}
              for j in (8.0, 20.0)],
          "sweep": [{"j_max": j, "jerk_limited_s": 1 + 1 / j, "double_s_s": 1.05 + 1 / j, "lower_bound_s": 1 + 0.5 / j}
                    for j in (1.0, 10.0, 100.0)]}


def test_the_json_and_the_figure_are_written(tmp_path):
    write_jerk(RESULT, tmp_path)
    assert json.loads((tmp_path / "jerk_limited.json").read_text())["points"][0]["j_max"] == 8.0
    assert (tmp_path / "jerk_limited.png").stat().st_size > 10_000


def test_the_summary_says_how_fast_against_the_dual_s_and_the_bound():
    law = {"duration_s": 1.2, "duration_over_time_optimal_bound": 1.2, "feasible": True, "binding_constraint": "",
           "cruise_vibration_rms_mm": 0.004, "residual_rms_mm": 0.09}
    fast = {"limits": [0.18, 0.8, 8.0], "double_s": law | {"duration_s": 1.5}, "jerk_limited": law,
            "robust_jerk_limited": law | {"duration_s": 1.26}}
    (line,) = _jerk_limited(fast)
    assert "j_max 8.0 m/s³" in line and "1.200 s (1.20 × the bound, 20.0% faster than the dual-S above)" in line
    assert "takes 1.260 s" in line and "feasible under Eq 58" in line
    assert _jerk_limited({"limits": [0.18, 0.8, 8.0]}) == []
