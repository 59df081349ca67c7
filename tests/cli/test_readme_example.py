"""README's scenario example, run as README says: saved in the repository's root (here a copy of
the 6R test arm under tmp_path/tests/data), then pose -> simulate -> optimize (small) -> export."""
import csv
import json
import re
import shutil

import pytest

from cli_helpers import ROOT, weld_robot


def readme_scenario() -> str:
    """The ```yaml block under README's "A scenario" heading."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## A scenario"):]
    m = re.search(r"```yaml\n(.*?)```", section, re.S)
    assert m, "README's scenario section has no ```yaml block"
    return m.group(1)


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    d = tmp_path_factory.mktemp("readme")
    (d / "tests" / "data").mkdir(parents=True)
    shutil.copy(ROOT / "tests" / "data" / "six_r_arm.urdf", d / "tests" / "data")
    (d / "my_seam.yaml").write_text(readme_scenario())
    return d


def test_the_example_names_the_test_arm_with_motor_side_limits():
    text = readme_scenario()
    assert "model: tests/data/six_r_arm.urdf" in text
    torque = [float(x) for x in re.search(r"torque: \[(.*?)\]", text).group(1).split(",")]
    assert len(torque) == 6 and max(torque) <= 10       # motor-side N m behind a 100:1 reducer


def test_pose_simulate_optimize_export(clone):
    r = weld_robot("pose", "--scenario", "my_seam.yaml", cwd=clone)
    assert r.returncode == 0, r.stderr
    assert "position        [0.6355, 0.1091, 0.3280] m" in r.stdout and "headroom" in r.stdout
    r = weld_robot("simulate", "--scenario", "my_seam.yaml", "--out", "c", cwd=clone)
    assert r.returncode == 0, r.stderr
    c = json.loads((clone / "c" / "candidate.json").read_text())
    assert c["feasible"] and (clone / "c" / "joints.png").stat().st_size > 10_000
    r = weld_robot("optimize", "--scenario", "my_seam.yaml", "--pop", "6", "--gen", "2", "--workers", "1",
                   "--out", "o", cwd=clone)
    assert r.returncode == 0, r.stderr
    schemes = json.loads((clone / "o" / "schemes.json").read_text())
    assert set(schemes) == {"A", "B", "C"} and (clone / "o" / "pareto.csv").is_file()
    r = weld_robot("export", "--scenario", "my_seam.yaml", "--scheme", "B", "--schemes", "o/schemes.json",
                   "--rate", "250", "--out", "x", cwd=clone)
    assert r.returncode == 0, r.stderr
    plan = json.loads((clone / "x" / "plan.json").read_text())
    assert plan["feasible_under_eq58"] is True and plan["limits_along_seam"]["v_max_m_s"] == schemes["B"]["v_max_m_s"]
    with open(clone / "x" / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0][:2] == ["t", "j1_position"] and len(rows) - 1 == plan["samples"]     # the URDF's joint names
    assert (clone / "x" / "torch.csv").is_file()
