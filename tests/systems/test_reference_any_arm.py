"""The reference diagram on arms other than the paper's (slow: minutes each).

* README's 6R example (my_seam.yaml as the README writes it), the UR5-size arm
  (tests/data/ur5_like_seam.yaml) and example-robot-data's UR5 with a 1.2 kg torch, its TCP 0.15 m
  out (tests/data/ur5_seam.yaml): one dual-S through the fast and the reference diagram, both finite
  and the reference's maximum torch path error within 25 % of the fast diagram's.
* An export on the 6R test arm checked on its own scenario with the reference diagram reproduces the
  export's predicted maximum path error within 2 %; the reference torch path, measured with 20 um of
  noise on a clock 50 ms off, gives its cross-track maximum within 5 um of the truth (the clean
  path's distance to the seam, each point's minimised by a scalar search within 2 mm of its
  s(t), not the measurement's nearest-point search) and the offset within 2 ms.
"""
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cli_helpers import ROOT, SIX_R  # noqa: E402

from weld_robot.evaluation.plan import law_on, make_plan  # noqa: E402
from weld_robot.evaluation.simulate import evaluate  # noqa: E402
from weld_robot.reports.export import write_export  # noqa: E402
from weld_robot.scenario import load_scenario  # noqa: E402
from weld_robot.studies.check import check_samples, read_plan  # noqa: E402
from weld_robot.studies.export import export_plan  # noqa: E402
from weld_robot.studies.measured import MeasuredPath, compare_measured  # noqa: E402
from weld_robot.task import build_task  # noqa: E402


def readme_scenario(folder: Path) -> Path:
    block = re.search(r"```yaml\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    path = folder / "my_seam.yaml"
    path.write_text(block.replace("model: tests/data/six_r_arm.urdf", f"model: {ROOT / 'tests/data/six_r_arm.urdf'}"))
    return path


@pytest.mark.slow
@pytest.mark.parametrize("which", ["readme", "ur5_like", "ur5_with_tool"])
def test_the_reference_agrees_with_the_fast_diagram(tmp_path, which):
    scenario = readme_scenario(tmp_path) if which == "readme" else \
        ROOT / "tests" / "data" / {"ur5_like": "ur5_like_seam.yaml", "ur5_with_tool": "ur5_seam.yaml"}[which]
    plan = make_plan(scenario)
    law = law_on(plan, "double_s", 0.05, 0.1, 0.3)
    fast = evaluate(plan, [law])[0][0]
    ref = evaluate(plan, [law], reference=True)[0][0]
    f, r = fast.path_error["path_error_max_mm"], ref.path_error["path_error_max_mm"]
    print(f"{which}: path error max fast {f:.4g} mm, reference {r:.4g} mm; energy {fast.Ob2_J:.4g} J, {ref.Ob2_J:.4g} J")
    assert np.isfinite(ref.Ob2_J) and abs(ref.Ob2_J - fast.Ob2_J) <= 0.05 * fast.Ob2_J
    assert abs(r - f) <= 0.25 * f


@pytest.mark.slow
def test_the_reference_check_reproduces_the_export_and_a_measurement_of_it(tmp_path):
    x = export_plan(load_scenario(SIX_R), "double_s", (0.05, 0.1, 0.3), 250.0)
    write_export(x, tmp_path)
    samples = read_plan(tmp_path)
    r = check_samples(load_scenario(SIX_R), samples, "reference")
    predicted = x["plan"]["torch_path_error"]["with_this_plan"]["path_error_max_mm"]
    print(f"reference check {r['torch_path_error']['path_error_max_mm']:.5g} mm, predicted {predicted:.5g} mm")
    assert r["torch_path_error"]["path_error_max_mm"] == pytest.approx(predicted, rel=0.02)

    seam = build_task(SIX_R).path
    t, s, e = r["series"]["t"], r["series"]["s"], r["series"]["e"][:, :3]
    clean = seam.position(s) + e
    w0, w1 = samples.weld_window
    inside = np.flatnonzero((t >= w0) & (t <= w1))
    distance = lambda k: minimize_scalar(lambda x: float(np.linalg.norm(clean[k] - seam.position(np.array(x)))),
                                         bounds=(s[k] - 2e-3, s[k] + 2e-3), method="bounded",
                                         options={"xatol": 1e-10}).fun
    truth = max(distance(k) for k in inside[::4])
    p = clean + 20e-6 * np.random.default_rng(11).normal(size=e.shape)
    m = compare_measured(seam, MeasuredPath(t + 0.05, p, None, "reference"), samples.t, samples.s, samples.weld_window)
    print(f"measured cross-track max {m['cross_track']['max_mm'] * 1e3:.2f} um, truth {truth * 1e6:.2f} um, "
          f"offset {m['clock_offset_s'] * 1e3:.3f} ms")
    assert abs(m["cross_track"]["max_mm"] * 1e-3 - truth) <= 5e-6
    assert abs(m["clock_offset_s"] - 0.05) <= 2e-3
