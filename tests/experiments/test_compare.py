"""Smoke tests of compare_laws.py and compare_quintic.py with shrunken settings."""
import json

import numpy as np
import pytest
from hypervolume import frame_hypervolume
from experiment_helpers import run


def test_compare_laws_small(tmp_path):
    r = run("compare_laws.py", "--pop", "6", "--gen", "2", "--workers", "1", "--regimes", "fast",
            "--families", "double_s", "synced_double_s", "quintic", "--out", "l", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    laws = json.loads((tmp_path / "l" / "laws.json").read_text())
    reg = laws["regimes"]["fast"]
    assert reg["bounds"] == [[0.05, 0.1, 1.0], [0.4, 4.0, 40.0]]
    for vib in ("cruise", "residual"):
        o = reg["objectives"][vib]
        assert set(o["families"]) == {"double_s", "synced_double_s", "quintic"}
        ideal, nadir = np.array(o["frame"]["ideal"]), np.array(o["frame"]["nadir"])
        for fam in o["families"].values():
            F = np.array(fam["front"]["F"]).reshape(-1, 3)
            # one frame for every family: the hypervolume of the front in it, by brute force
            assert fam["hypervolume"] == pytest.approx(frame_hypervolume(F, ideal, nadir), rel=1e-9)
            log = lambda v: np.log10(np.maximum(v, 1e-9))
            assert fam["hypervolume_time_log_vibration"] == pytest.approx(frame_hypervolume(
                np.c_[F[:, 0], log(F[:, 2])], (ideal[0], log(ideal[2])), (nadir[0], log(nadir[2]))), rel=1e-9)
            best = fam["best_at_scheme_B_duration"]
            if best is not None:
                assert abs(best["Ob1_s"] / reg["scheme_B"]["duration_s"] - 1) <= 0.01
    # the seam's time-optimal bound beside every front, inside tests/along_path/test_time_optimal.py's
    # bracket (Toppra without torques 0.643 s; the torque-scaled profile 1.398 s)
    assert 0.643 < laws["time_optimal_bound"]["duration_s"] < 1.398
    at = reg["at_scheme_B"]
    assert at["synced_double_s"]["Ob1_s"] >= at["double_s"]["Ob1_s"]
    assert at["quintic"]["Ob1_s"] == pytest.approx(at["double_s"]["Ob1_s"])
    assert f"x{at['synced_double_s']['vs_double_s']['residual_rms_mm']:.3f}" in reg["verdict"]
    assert (tmp_path / "l" / "laws.png").stat().st_size > 10_000
    r = run("compare_laws.py", "--families", "synced_double_s", "--out", "bad", cwd=tmp_path)
    assert r.returncode == 2 and "double_s is needed" in r.stderr


@pytest.mark.slow
def test_compare_laws_robust_fronts(tmp_path):
    """--uncertainty adds each family's robust front (NSGA-II on the worst case over the band) and
    the verdict names the family that wins when the model is off."""
    r = run("compare_laws.py", "--pop", "6", "--gen", "2", "--workers", "1", "--regimes", "fast",
            "--families", "double_s", "zvd_double_s", "--uncertainty", "0.1", "--out", "l", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    reg = json.loads((tmp_path / "l" / "laws.json").read_text())["regimes"]["fast"]
    o = reg["objectives"]["residual"]
    assert o["robust"]["band"] == 0.1 and set(o["robust"]["families"]) == {"double_s", "zvd_double_s"}
    for fam, v in o["robust"]["families"].items():
        assert len(v["front"]["F"]) > 0
    assert "wins when the model is off" in reg["verdict"]


def test_compare_quintic(tmp_path):
    r = run("compare_quintic.py", "--sweep", "3", "12", "7", "--out", "q", cwd=tmp_path)   # a coarse sweep
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "q" / "compare.json").read_text())
    assert set(c["laws"]) == {"dual_s_B", "quintic", "dual_s_B_zv", "dual_s_B_zvd", "time_optimal_upper_bounds",
                              "synced_B_limits", "synced_at_B_duration", "zvd_at_B_duration"}
    d, q = c["laws"]["dual_s_B"], c["laws"]["quintic"]
    # the structure-aware laws: at B's duration to 1e-6, never faster at B's limits, their numbers in the verdict
    for k in ("synced_at_B_duration", "zvd_at_B_duration"):
        assert c["laws"][k]["duration_s"] == pytest.approx(d["duration_s"], rel=1e-6)
    s = c["laws"]["synced_B_limits"]
    assert s["duration_s"] >= d["duration_s"]
    assert f"x{s['residual_rms_mm'] / d['residual_rms_mm']:.3f}" in c["structure_aware_verdict"]
    assert f"{c['laws']['synced_at_B_duration']['cruise_vibration_rms_mm'] * 1e3:.3g} µm" in c["structure_aware_verdict"]
    assert q["duration_s"] == pytest.approx(d["duration_s"])
    # quasi-static: Eq 57's ratio follows the ratio of the two laws' RMS path accelerations, here
    # computed on their own (the quintic's in closed form, sqrt(120/7) L / T^2)
    from weld_robot.trajectory.double_s import DoubleS
    L, T = c["arc_length_m"], d["duration_s"]
    tt = np.linspace(0.0, T, 20001)
    rms_d = np.sqrt(np.trapezoid(DoubleS(0.0, L, *c["scheme_B"]).evaluate(tt)[2] ** 2, tt) / T)
    acc_ratio = rms_d / (np.sqrt(120 / 7) * L / T**2)
    assert d["Ob3_mm"] / q["Ob3_mm"] == pytest.approx(acc_ratio, rel=0.05)
    change = d["Ob3_mm"] / q["Ob3_mm"] - 1
    assert f"{change:+.1%}" in c["verdict"]            # the verdict states the measured change
    assert c["claim_reproduced"] == (change <= -0.43)
    sweep = c["first_mode_sweep"]
    assert len(sweep) == 7 and min(x["first_mode_hz"] for x in sweep) <= 3.01 and max(x["first_mode_hz"] for x in sweep) >= 11.99
    for x in sweep:                       # Eq 57 stays quasi-static; the residual swings
        assert x["Ob3_ratio"] == pytest.approx(acc_ratio, rel=0.05)
    ratios = [x["residual_ratio"] for x in sweep]
    assert max(ratios) > 1.5 * min(ratios)
    assert (tmp_path / "q" / "fig18_compare.png").stat().st_size > 10_000
