"""Smoke tests of optimize_trajectory.py with shrunken settings."""
import csv
import json
import re

import pytest
from experiment_helpers import run


@pytest.mark.parametrize("algorithm", ["nsga2", pytest.param("sms-emoa", marks=pytest.mark.slow)])
def test_optimize_trajectory_small(tmp_path, algorithm):
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--seed", "3", "--workers", "1",
            "--algorithm", algorithm, "--out", "o", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    o = tmp_path / "o"
    header = (o / "pareto.csv").read_text().splitlines()[0]
    assert header.startswith("v_max_m_s,a_max_m_s2,j_max_m_s3,Ob1_s,Ob2_J,Ob3_mm,g_position")
    # each scheme, re-evaluated at the experiments' fidelity (5 ms, every Ritz coordinate) for
    # schemes.json, is a point of the front the optimiser scored at its own step: the two
    # diagrams agree within the step guard's 1 %
    schemes = json.loads((o / "schemes.json").read_text())
    assert set(schemes) == {"A", "B", "C"}
    rows = list(csv.DictReader(open(o / "pareto.csv")))
    for s in schemes.values():
        row = next(r for r in rows if float(r["v_max_m_s"]) == pytest.approx(s["v_max_m_s"], rel=1e-12)
                   and float(r["j_max_m_s3"]) == pytest.approx(s["j_max_m_s3"], rel=1e-12))
        assert float(row["Ob1_s"]) == pytest.approx(s["Ob1_s"], rel=1e-12)
        for key in ("Ob2_J", "Ob3_mm"):
            assert float(row[key]) == pytest.approx(s[key], rel=0.01), key
    assert len((o / "history.csv").read_text().splitlines()) == 3
    assert (o / "fig11_pareto.png").stat().st_size > 10_000
    assert "gen   2/2" in r.stdout
    # the guard's step (80 ms on the paper's task) within the first mode's Nyquist limit (f1 up to 6.1 Hz)
    fid = json.loads((o / "fidelity.json").read_text())
    piece = fid["stepping"]["flex_step"] / fid["stepping"]["samples"]
    assert piece <= fid["nyquist_step_s"] < 1 / (2 * 5.5)
    assert f"no piece above {fid['nyquist_step_s'] * 1e3:.1f} ms, the first mode's Nyquist limit" in r.stdout


@pytest.mark.slow
def test_optimize_trajectory_other_families_and_objectives(tmp_path):
    """--law and --vibration: the synchronised dual-S on the cruise vibration, the quintic (one
    variable, its duration) on the residual; the guard's settings in fidelity.json.  Slow: the
    guard chooses the step for these families on their own."""
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--law", "synced_double_s",
            "--vibration", "cruise", "--lower", "0.05", "0.1", "1", "--upper", "0.4", "4", "40", "--out", "s", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "s" / "pareto.csv").read_text().splitlines()[0]
    assert header.startswith("v_max_m_s,a_max_m_s2,j_max_m_s3,Ob1_s,Ob2_J,cruise_vibration_rms_mm,g_position")
    fid = json.loads((tmp_path / "s" / "fidelity.json").read_text())
    assert fid["objectives"][2] == "cruise_vibration_rms_mm"
    s = fid["stepping"]
    assert f"{s['flex_step'] / s['samples'] * 1e3:g} ms pieces ({s['samples']} to a {s['flex_step'] * 1e3:g} ms step)" in r.stdout
    B = json.loads((tmp_path / "s" / "schemes.json").read_text())["B"]
    assert B["synchronised_jerk_phases"]["whole_periods"] and B["cruise_window"]["definition"] == "the constant-speed phase"
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--law", "quintic",
            "--vibration", "residual", "--lower", "0.05", "0.1", "1", "--upper", "0.4", "4", "40", "--out", "q",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "q" / "pareto.csv").read_text().splitlines()[0]
    assert header.startswith("duration_s,Ob1_s,Ob2_J,residual_rms_mm,g_position")
    r = run("optimize_trajectory.py", "--vibration", "loud", "--out", "x", cwd=tmp_path)
    assert r.returncode == 2 and "argument --vibration: invalid choice: 'loud'" in r.stderr
    assert not (tmp_path / "x").exists()


def test_optimize_with_no_feasible_candidate_names_the_least_violating_one(tmp_path):
    """Torque limits no timing in the bounds can hold: one line naming the least violating
    candidate and its binding constraint (a drive's motor-side torque against its limit)."""
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "1", "--workers", "1", "--set",
            "limits.torque=[0.05,0.05,0.05,0.05,0.05,0.05]", "--out", "o", cwd=tmp_path)
    assert r.returncode == 2
    line = r.stderr.strip()
    assert len(line.splitlines()) == 1
    assert re.search(r"no feasible candidate among the \d+ of the front; the least violating, x = \[.*\], breaks "
                     r"Eq 58: drive \d motor-side torque [\d.]+ N m against its limit 0.05 N m", line), line
