"""Bad scenario files: every experiment refuses them in one line naming the field, the value and
why, exits non-zero, prints no traceback and writes nothing."""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from weld_robot.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
SIX_R = DATA / "six_r_seam.yaml"

# each bad scenario is the six-R test scenario with overrides (--set KEY=VALUE on the command line)
CASES = {
    "unknown key": ({"robot.gravty": 9.81},
                    "robot.gravty is not a known field (known: model, frame, q_start, gravity, params)"),
    "ill-typed value": ({"robot.gravity": "lots"}, "robot.gravity = 'lots' is not a number"),
    "missing model file": ({"robot.model": "nowhere.urdf"}, "robot.model = 'nowhere.urdf': no such file"),
    "frame the model lacks": ({"robot.frame": "tool9"}, "robot.frame = 'tool9' is not a frame of"),
    "unreachable seam point": ({"seam.segments[0].line.to": [0.6355, 2.5, 0.328]}, "is not reachable from seed"),
    "blend longer than its segment": ({"seam.blend_radius": 0.2},
                                      "seam.blend_radius = 0.2 m is longer than segment 1 (a line of 0.05093 m) allows"),
    "weave the limits cannot follow": ({"seam.weave.wavelength": 0.0005, "seam.weave.amplitude": 0.02},
                                       "seam.weave = {amplitude: 0.02, wavelength: 0.0005}: cruising at the slowest "
                                       "v_max (bounds.lower[0] = 0.01 m/s) joint 4 needs"),
    "q_start outside the limits": ({"robot.q_start[2]": 3.5},
                                   "robot.q_start[2] = 3.5 rad is outside joint 3's limits [-3.14, 3.14] rad"),
}


def sets(overrides: dict) -> list[str]:
    """--set arguments for overrides."""
    return [a for k, v in overrides.items() for a in ("--set", f"{k}={yaml.safe_dump(v, default_flow_style=True).strip().removesuffix('...').strip()}")]


def refuse(script: str, overrides: dict, tmp_path: Path, *args: str) -> str:
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / script), "--scenario", str(SIX_R),
                        *sets(overrides), *args, "--out", str(out)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode != 0
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not out.exists()
    return r.stderr


@pytest.mark.parametrize("case", list(CASES))
def test_a_bad_scenario_is_refused_in_one_line(tmp_path, case):
    overrides, message = CASES[case]
    err = refuse("simulate_candidate.py", overrides, tmp_path, "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3")
    assert message in err and str(SIX_R) in err


def test_a_joint_limit_crossed_along_the_seam_names_the_joint_and_where(tmp_path):
    narrow = tmp_path / "narrow.urdf"
    text = (DATA / "six_r_arm.urdf").read_text().splitlines()
    narrow.write_text("\n".join(line.replace('lower="-6.28" upper="6.28"', 'lower="-0.05" upper="0.05"')
                                if 'name="j1"' in line else line for line in text))
    err = refuse("simulate_candidate.py", {"robot.model": str(narrow)}, tmp_path,
                 "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3")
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
    overrides, message = CASES["unknown key"]
    assert message in refuse(script, overrides, tmp_path, *args)


def test_an_override_is_checked_like_the_file_and_counts_in_the_digest():
    """load_scenario's overrides: the value lands where the key says, a key the file does not
    have is refused, and the digest (what checkpoints compare) changes with them."""
    plain = load_scenario(SIX_R)
    other = load_scenario(SIX_R, {"limits.torque[1]": 40.0})
    assert other.limits.torque[1] == 40.0 and plain.limits.torque[1] != 40.0
    assert other.digest() != plain.digest() == load_scenario(SIX_R).digest()
    with pytest.raises(ValueError, match="limits.torqe is not a known field"):
        load_scenario(SIX_R, {"limits.torqe": [1.0] * 6})
    with pytest.raises(ValueError, match="seam.segments\\[7\\]"):
        load_scenario(SIX_R, {"seam.segments[7].line.to": [0, 0, 0]})
