"""The whole pipeline on an arm nobody here wrote (tests/data/six_r_arm.urdf, a generic 6R with
inertias) along a line + rounded corner + arc seam with a weave, its structure generated from the
URDF: modes, one candidate, a 6 x 2 optimisation and the exported plan a controller would load."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "tests" / "data" / "six_r_seam.yaml"
pytestmark = pytest.mark.slow          # README's example (tests/cli/test_readme_example.py) runs the same commands quicker


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / script), "--scenario", str(SCENARIO), *args],
                       cwd=cwd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return r


def columns(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([r[k] for r in rows[1:]]) for k, name in enumerate(rows[0])
            if name not in ("feasible", "status")}


def numeric(path: Path) -> dict[str, np.ndarray]:
    return {k: v.astype(float) for k, v in columns(path).items()}


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory):
    d = tmp_path_factory.mktemp("six_r")
    run("modal_validation.py", "--out", "m", cwd=d)
    run("simulate_candidate.py", "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3", "--out", "c", cwd=d)
    run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--out", "o", cwd=d)
    run("export_plan.py", "--scheme", "B", "--schemes", "o/schemes.json", "--rate", "250", "--out", "x", cwd=d)
    return d


def test_modes_of_the_generated_structure(pipeline):
    m = json.loads((pipeline / "m" / "modal.json").read_text())
    f = np.array(m["frequencies_hz"])
    assert np.all(np.diff(f) >= 0) and 1.0 < f[0] < 500.0      # an arm's first mode, not a rigid-body mode
    assert any(x["seen_at_torch"] for x in m["modes"])
    assert len(m["frequencies_along_path"]["s_m"]) > 2


def test_one_candidate_on_the_seam(pipeline):
    """The candidate's duration is Ruckig's time-optimal jerk-limited profile over its seam, and
    the torch's path through the exported plan (forward kinematics of its joints, a polyline of
    250 Hz samples) is that seam's length times a sine weave's length factor, the mean of
    sqrt(1 + (2 pi A / lambda)^2 cos^2) over a period (to 1 %: the seam's corner and its
    curvature change it a little)."""
    ruckig = pytest.importorskip("ruckig")
    c = json.loads((pipeline / "c" / "candidate.json").read_text())
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [c["arc_length_m"]], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [0.05], [0.1], [0.3]
    traj = ruckig.Trajectory(1)
    ruckig.Ruckig(1).calculate(inp, traj)
    assert c["Ob1_s"] == pytest.approx(traj.duration, rel=1e-7)
    from weld_robot.task import build_task
    task = build_task(SCENARIO)
    tr = numeric(pipeline / "x" / "trajectory.csv")
    Q = np.column_stack([tr[f"j{j}_position"] for j in range(1, 7)])
    p = np.array([task.dyn.arm.pose(task.dyn.context(q)).translation() for q in Q])
    weave = task.scenario.seam.weave
    k = 2 * np.pi * weave.amplitude / weave.wavelength
    x = np.linspace(0.0, 2 * np.pi, 100001)
    factor = np.mean(np.sqrt(1 + k * k * np.cos(x) ** 2))
    assert np.linalg.norm(np.diff(p, axis=0), axis=1).sum() == pytest.approx(c["arc_length_m"] * factor, rel=0.01)


def test_the_front_is_non_dominated_and_feasible_as_flagged(pipeline):
    """pareto.csv: no point dominates another (pairwise, by brute force), and each point's
    feasible flag is whether all four of its Eq 58 constraints are <= 0."""
    rows = list(csv.DictReader(open(pipeline / "o" / "pareto.csv")))
    F = np.array([[float(r[k]) for k in ("Ob1_s", "Ob2_J", "Ob3_mm")] for r in rows])
    assert len(F) >= 1
    for i, a in enumerate(F):
        for j, b in enumerate(F):
            assert i == j or not (np.all(b <= a) and np.any(b < a)), (i, j)
    for r in rows:
        g = [float(r[f"g_{c}"]) for c in ("position", "speed", "acceleration", "torque")]
        assert (r["feasible"] == "True") == all(x <= 0 for x in g)
    assert set(json.loads((pipeline / "o" / "schemes.json").read_text())) == {"A", "B", "C"}


def test_the_exported_plan_is_consistent(pipeline):
    """Integrating the exported velocities gives the exported positions (trapezoid rule with its
    end correction -h^2/12 [qdot'] from the exported accelerations: error O(h^4)); the torch poses
    are the arm's forward kinematics of the exported joints, and the plan names the scenario by
    its digest.  (That qddot is the exact derivative of qdot: tests/along_path/test_path_tables.py.)"""
    x = pipeline / "x"
    tr, torch = numeric(x / "trajectory.csv"), numeric(x / "torch.csv")
    plan = json.loads((x / "plan.json").read_text())
    t, h = tr["t"], 1 / 250
    assert np.allclose(np.diff(t), h) and 0 <= t[-1] - plan["duration_s"] < h
    for j in range(1, 7):
        q, qd, qdd = tr[f"j{j}_position"], tr[f"j{j}_velocity"], tr[f"j{j}_acceleration"]
        integral = q[0] + np.r_[0, np.cumsum(0.5 * (qd[1:] + qd[:-1]) * h)] - h**2 / 12 * (qdd - qdd[0])
        assert np.abs(integral - q).max() <= 1e-8 * max(np.ptp(q), 1e-3), j
    from weld_robot.scenario import load_scenario
    from weld_robot.task import build_task
    assert plan["scenario_sha256"] == load_scenario(SCENARIO).digest()
    task = build_task(SCENARIO)
    arm = task.dyn.arm
    for k in np.linspace(0, len(t) - 1, 7).astype(int):
        q = np.array([tr[f"j{j}_position"][k] for j in range(1, 7)])
        p = arm.pose(task.dyn.context(q)).translation()
        np.testing.assert_allclose(p, [torch["x"][k], torch["y"][k], torch["z"][k]], atol=1e-6)
