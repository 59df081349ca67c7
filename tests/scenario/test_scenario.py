"""Bad scenario files: every experiment refuses them in one line naming the field, the value and
why, exits non-zero, prints no traceback and writes nothing."""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from weld_robot.scenario import load_scenario
from weld_robot.scenario.schema import file_label

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
SIX_R = DATA / "six_r_seam.yaml"

# each bad scenario is the six-R test scenario with overrides (--set KEY=VALUE on the command line)
CASES = {
    "unknown key": ({"robot.gravty": 9.81},
                    "robot.gravty is not a known field (known: model, frame, q_start, gravity, params, tool, package_path)"),
    "ill-typed value": ({"robot.gravity": "lots"}, "robot.gravity = 'lots' is not a number"),
    "missing model file": ({"robot.model": "nowhere.urdf"}, "robot.model = 'nowhere.urdf': no such file"),
    "frame the model lacks": ({"robot.frame": "tool9"}, "robot.frame = 'tool9' is not a frame of"),
    "unreachable seam point": ({"seam.segments[0].line.to": [0.6355, 2.5, 0.328]}, "seam.segments[0].line.to = [0.6355, 2.5, 0.328] m is not reachable; it is 2.591 m from the arm's base"),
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


def refuse(script: str, overrides: dict, tmp_path: Path, *args: str, status: int | None = None) -> str:
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / script), "--scenario", str(SIX_R),
                        *sets(overrides), *args, "--out", str(out)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode != 0 and (status is None or r.returncode == status)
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
    ("calibrate.py", ()),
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


# ---------------------------------------------------------------------------------- measurements

Q = [0.0, -1.2, 1.4, -1.8, -1.57, 0.0]
TABLE = {"frequencies_hz": [20.0, 30.0], "at": {"joints": Q}}
A_FILE = str(SIX_R)          # any existing file: a recording's content is read when it is calibrated


def measured(*pairs, base=None) -> dict:
    """Overrides: a measurements section (default one modal table), then each (key, value)."""
    out = {"measurements": {"modes": [TABLE]} if base is None else base}
    out.update(pairs)
    return out


RECORDING = {"recordings": [{"file": A_FILE, "at": {"s": 0.0}}]}
MEASUREMENT_CASES = {       # refused by load_scenario
    "not a mapping": ({"measurements": "lots"}, "measurements must be a mapping of fields, got 'lots'"),
    "empty": (measured(base={}), "measurements has no modes and no recordings"),
    "unknown key": (measured(("measurements.modes[0].frequency", [1.0])),
                    "measurements.modes[0].frequency is not a known field (known: frequencies_hz, at, "
                    "damping_ratios, directions, axes)"),
    "ill-typed": (measured(("measurements.modes[0].frequencies_hz", "many")),
                  "measurements.modes[0].frequencies_hz = 'many' must be a list"),
    "no frequencies": (measured(("measurements.modes[0].frequencies_hz", [])),
                       "measurements.modes[0].frequencies_hz is empty"),
    "decreasing": (measured(("measurements.modes[0].frequencies_hz", [30.0, 20.0])),
                   "measurements.modes[0].frequencies_hz = [30.0, 20.0] must increase"),
    "non-positive": (measured(("measurements.modes[0].frequencies_hz", [0.0, 20.0])),
                     "measurements.modes[0].frequencies_hz[0] = 0.0 must be a finite number > 0"),
    "damping count": (measured(("measurements.modes[0].damping_ratios", [0.01])),
                      "measurements.modes[0].damping_ratios has 1 values; 2 expected"),
    "damping range": (measured(("measurements.modes[0].damping_ratios", [0.01, 1.5])),
                      "measurements.modes[0].damping_ratios[1] = 1.5 must be in [0, 1)"),
    "direction size": (measured(("measurements.modes[0].directions", [[1, 0, 0], [0, 1]])),
                       "measurements.modes[0].directions[1] has 2 values; 3 expected"),
    "zero direction": (measured(("measurements.modes[0].directions", [[1, 0, 0], [0, 0, 0]])),
                       "measurements.modes[0].directions[1] = [0.0, 0.0, 0.0] must not be zero"),
    "no pose": (measured(base={"modes": [{"frequencies_hz": [20.0]}]}),
                "measurements.modes[0].at is missing: give {joints: [rad, ...]} or {s: m along the seam}"),
    "two poses": (measured(("measurements.modes[0].at.s", 0.1)),
                  "measurements.modes[0].at must be exactly one of joints (rad) or s (m along the seam)"),
    "negative s": (measured(base={"modes": [{"frequencies_hz": [20.0], "at": {"s": -0.1}}]}),
                   "measurements.modes[0].at.s = -0.1 m must be >= 0"),
    "axes": (measured(("measurements.modes[0].axes", "tool")),
             "measurements.modes[0].axes = 'tool' does not exist; choose torch or world"),
    "no recording file": (measured(base={"recordings": [{"file": "nowhere.csv", "at": {"s": 0.0}}]}),
                          "measurements.recordings[0].file = 'nowhere.csv': no such file"),
    "band": (measured(("measurements.recordings[0].band", [30.0, 20.0]), base=RECORDING),
             "measurements.recordings[0].band = [30.0, 20.0] Hz: 0 <= low < high expected"),
    "start": (measured(("measurements.recordings[0].start", -1.0), base=RECORDING),
              "measurements.recordings[0].start = -1.0 s must be >= 0"),
    "max_modes": (measured(("measurements.recordings[0].max_modes", 0), base=RECORDING),
                  "measurements.recordings[0].max_modes = 0 must be >= 1"),
    "held-out name": (measured(("measurements.held_out", ["mode[0]"])),
                      "measurements.held_out[0] = 'mode[0]' names no measurement; modes[i], "
                      "modes[i].frequencies_hz[k] or recordings[i] (indices from 0) expected"),
    "held-out recording's mode": (measured(("measurements.held_out", ["recordings[0].frequencies_hz[0]"]), base=RECORDING),
                                  "measurements.held_out[0] = 'recordings[0].frequencies_hz[0]' names no measurement"),
    "held-out entry": (measured(("measurements.held_out", ["modes[3]"])),
                       "measurements.held_out[0] = 'modes[3]': there is 1 modes entry"),
    "held-out frequency": (measured(("measurements.held_out", ["modes[0].frequencies_hz[5]"])),
                           "measurements.held_out[0] = 'modes[0].frequencies_hz[5]': modes[0] has 2 frequencies"),
    "held out twice": (measured(("measurements.held_out", ["modes[0]", "modes[0].frequencies_hz[1]"])),
                       "measurements.held_out[1] = 'modes[0].frequencies_hz[1]' is already held out by "
                       "measurements.held_out[0]"),
    "everything held out": (measured(("measurements.held_out", ["modes[0].frequencies_hz[0]",
                                                                "modes[0].frequencies_hz[1]"])),
                            "measurements.held_out holds out every measured frequency"),
    "parameter name": (measured(("measurements.fit", ["drive one"])),
                       "measurements.fit[0] = 'drive one' is not a parameter; one of 'drive K'"),
    "parameter twice": (measured(("measurements.fit", ["drive 1", "drive 1"])),
                        "measurements.fit[1] = 'drive 1' is measurements.fit[0] again"),
    "no parameter": (measured(("measurements.fit", [])), "measurements.fit is empty"),
}
BUILD_CASES = {             # refused by build_task (they need the robot, the seam or the structure)
    "joint count": (measured(("measurements.modes[0].at.joints", Q[:5])),
                    "measurements.modes[0].at.joints has 5 values; the arm in six_r_arm.urdf has 6 joints"),
    "joint limits": (measured(("measurements.modes[0].at.joints[2]", 3.5)),
                     "measurements.modes[0].at.joints[2] = 3.5 rad is outside joint 3's limits [-3.14, 3.14] rad"),
    "beyond the seam": (measured(base={"modes": [{"frequencies_hz": [20.0], "at": {"s": 5.0}}]}),
                        "measurements.modes[0].at.s = 5.0 m is beyond the seam's end"),
    "no such motor": (measured(("measurements.fit", ["drive 7"])),
                      "measurements.fit[0]: 'drive 7': the structure has no motor 7"),
    "one component twice": (measured(("measurements.fit", ["drive 1", "reducer 1"])),
                            "measurements.fit: 'drive 1' and 'reducer 1' both set the reducer of 1"),
}


@pytest.mark.parametrize("case", list(MEASUREMENT_CASES) + list(BUILD_CASES))
def test_a_bad_measurement_is_refused_in_one_line(case):
    from weld_robot.task import build_task
    overrides, message = {**MEASUREMENT_CASES, **BUILD_CASES}[case]
    with pytest.raises(ValueError) as err:
        build_task(load_scenario(SIX_R, overrides)) if case in BUILD_CASES else load_scenario(SIX_R, overrides)
    text = str(err.value)
    assert "\n" not in text and text.startswith(file_label(SIX_R)) and message in text, text


def test_calibrate_refuses_a_bad_measurement_alike(tmp_path):
    overrides, message = MEASUREMENT_CASES["decreasing"]
    err = refuse("calibrate.py", overrides, tmp_path, status=2)
    assert message in err and str(SIX_R) in err
    err = refuse("calibrate.py", {}, tmp_path, status=2)
    assert "measurements is missing: a calibration needs modal tables or recordings" in err


def test_measurements_are_optional_and_count_in_the_digest(tmp_path):
    assert load_scenario(SIX_R).measurements is None
    tap = tmp_path / "tap.csv"
    tap.write_text("t,ax,ay,az\n")
    s = load_scenario(SIX_R, {"measurements": {"recordings": [{"file": str(tap), "at": {"s": 0.0}}]}})
    before = s.digest()
    tap.write_text("t,ax,ay,az\n0,0,0,0\n")
    assert s.digest() != before
    m = load_scenario(SIX_R, measured(("measurements.held_out", ["modes[0].frequencies_hz[1]"]))).measurements
    assert m.held_out_modes("modes", 0) == {1} and m.held_out_modes("recordings", 0) == set()
    m = load_scenario(SIX_R, measured(("measurements.held_out", ["modes[0]"]), base={"modes": [TABLE, TABLE]})).measurements
    assert m.held_out_modes("modes", 0) is None and m.held_out_modes("modes", 1) == set()
