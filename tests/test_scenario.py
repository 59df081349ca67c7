"""Bad scenario files: every experiment refuses them in one line naming the field, the value and
why, exits non-zero, prints no traceback and writes nothing."""
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import scenario_copy

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
SIX_R = DATA / "six_r_seam.yaml"
URDF = f"model: {DATA / 'six_r_arm.urdf'}"

CASES = {
    "unknown key": ([("  gravity: 9.81", "  gravity: 9.81\n  gravty: 9.81")],
                    "robot.gravty is not a known field (known: model, frame, q_start, gravity, params)"),
    "ill-typed value": ([("gravity: 9.81", "gravity: lots")], "robot.gravity = 'lots' is not a number"),
    "missing model file": ([(URDF, "model: nowhere.urdf")], "robot.model = 'nowhere.urdf': no such file"),
    "frame the model lacks": ([("frame: tool0", "frame: tool9")],
                              "robot.frame = 'tool9' is not a frame of"),
    "unreachable seam point": ([("line: {to: [0.6355, 0.16, 0.328]}", "line: {to: [0.6355, 2.5, 0.328]}")],
                               "is not reachable from seed"),
    "blend longer than its segment": ([("blend_radius: 0.005", "blend_radius: 0.2")],
                                      "seam.blend_radius = 0.2 m is longer than segment 1 (a line of 0.05093 m) allows"),
    "weave the limits cannot follow": ([("wavelength: 0.02}", "wavelength: 0.0005}"), ("amplitude: 0.002", "amplitude: 0.02")],
                                       "seam.weave = {amplitude: 0.02, wavelength: 0.0005}: cruising at the slowest "
                                       "v_max (bounds.lower[0] = 0.01 m/s) joint 4 needs"),
    "q_start outside the limits": ([("q_start: [0.0, -1.2, 1.4,", "q_start: [0.0, -1.2, 3.5,")],
                                   "robot.q_start[2] = 3.5 rad is outside joint 3's limits [-3.14, 3.14] rad"),
}


def bad_scenario(tmp_path: Path, replacements) -> Path:
    return scenario_copy(tmp_path, (f"model: six_r_arm.urdf", URDF), *replacements, source=SIX_R)


def refuse(script: str, scenario: Path, tmp_path: Path, *args: str) -> str:
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / script), "--scenario", str(scenario),
                        *args, "--out", str(out)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode != 0
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not out.exists()
    return r.stderr


@pytest.mark.parametrize("case", list(CASES))
def test_a_bad_scenario_is_refused_in_one_line(tmp_path, case):
    replacements, message = CASES[case]
    err = refuse("simulate_candidate.py", bad_scenario(tmp_path, replacements), tmp_path,
                 "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3")
    assert message in err and str(tmp_path / "six_r_seam.yaml") in err


def test_a_joint_limit_crossed_along_the_seam_names_the_joint_and_where(tmp_path):
    narrow = tmp_path / "narrow.urdf"
    text = (DATA / "six_r_arm.urdf").read_text().splitlines()
    narrow.write_text("\n".join(line.replace('lower="-6.28" upper="6.28"', 'lower="-0.05" upper="0.05"')
                                if 'name="j1"' in line else line for line in text))
    scenario = scenario_copy(tmp_path, ("model: six_r_arm.urdf", f"model: {narrow}"), source=SIX_R)
    err = refuse("simulate_candidate.py", scenario, tmp_path, "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3")
    assert "seam: the torch pose at s = 0.032 m" in err
    assert "joint 1 = 0.05" in err and "outside its limits [-0.0500, 0.0500] rad" in err


@pytest.mark.parametrize("script, args", [
    ("optimize_trajectory.py", ("--pop", "6", "--gen", "2", "--workers", "1")),
    ("exhaustive_front.py", ("--grid", "2", "--workers", "1")),
    ("modal_validation.py", ()),
    ("export_plan.py", ("--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3", "--rate", "250")),
    ("compare_quintic.py", ()),
    ("track_arc.py", ()),
    ("animate.py", ("--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3")),
])
def test_every_experiment_refuses_a_bad_scenario_alike(tmp_path, script, args):
    replacements, message = CASES["unknown key"]
    assert message in refuse(script, bad_scenario(tmp_path, replacements), tmp_path, *args)
