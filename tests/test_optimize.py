import csv
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from weld_robot import optimize
from weld_robot.candidate import CandidateEvaluator, EvaluatorSettings
from weld_robot.optimize import RunSettings, WeldTrajectoryProblem, run_nsga2
from weld_robot.params import DEFAULT_PARAMS

ROOT = Path(__file__).resolve().parent.parent


def tiny(**kw) -> RunSettings:
    return RunSettings(**({"pop": 8, "gen": 3, "seed": 7, "workers": 1} | kw))


def test_tiny_nsga2_end_to_end_and_deterministic(tmp_path):
    a = run_nsga2(tiny(), tmp_path / "a", log=lambda s: None)
    b = run_nsga2(tiny(), tmp_path / "b", log=lambda s: None)
    assert a["n_eval"] == b["n_eval"] == 24
    np.testing.assert_array_equal(a["F"], b["F"])
    np.testing.assert_array_equal(a["X"], b["X"])
    assert len((tmp_path / "a" / "history.csv").read_text().splitlines()) == 1 + 3
    # objectives are physical: durations within the bounds' dual-S durations, positive energy
    assert np.all((a["F"][:, 0] > 5) & (a["F"][:, 0] < 12)) and np.all(a["F"][:, 1] > 0)
    # two workers give the same front as one
    c = run_nsga2(tiny(workers=2), tmp_path / "c", log=lambda s: None)
    np.testing.assert_array_equal(a["X"], c["X"])
    # the pool's workers run single-threaded BLAS: equal to rounding
    np.testing.assert_allclose(a["F"], c["F"], rtol=1e-9)


def test_resume_after_a_kill(tmp_path):
    out = tmp_path / "run"
    script = ("import sys; from weld_robot.optimize import RunSettings, run_nsga2\n"
              "if __name__ == '__main__':\n"
              "    run_nsga2(RunSettings(pop=8, gen=4, seed=3, workers=1), sys.argv[1])\n")
    (tmp_path / "go.py").write_text(script)
    p = subprocess.Popen([sys.executable, str(tmp_path / "go.py"), str(out)], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 300
    while time.time() < deadline:
        h = out / "history.csv"
        if h.exists() and len(h.read_text().splitlines()) >= 3:   # two generations done
            break
        time.sleep(0.05)
    p.kill(); p.wait()
    done_before = len((out / "history.csv").read_text().splitlines()) - 1
    assert 2 <= done_before < 4, "the run was not interrupted mid-way"
    lines = []
    resumed = run_nsga2(RunSettings(pop=8, gen=4, seed=3, workers=1), out, log=lines.append)
    assert lines[0].startswith(f"resuming after generation {done_before}")
    fresh = run_nsga2(RunSettings(pop=8, gen=4, seed=3, workers=1), tmp_path / "fresh", log=lambda s: None)
    np.testing.assert_array_equal(resumed["F"], fresh["F"])
    assert resumed["n_eval"] == fresh["n_eval"]


def test_resume_refuses_other_settings(tmp_path):
    run_nsga2(RunSettings(pop=6, gen=1, seed=1, workers=1), tmp_path, log=lambda s: None)
    with pytest.raises(ValueError, match="is a run with pop=6, seed=1, gen=1"):
        run_nsga2(RunSettings(pop=8, gen=1, seed=1, workers=1), tmp_path, log=lambda s: None)


def test_dask_runner_against_a_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        r = run_nsga2(tiny(gen=2, scheduler=cluster.scheduler_address), tmp_path, log=lambda s: None)
    local = run_nsga2(tiny(gen=2), tmp_path / "local", log=lambda s: None)
    np.testing.assert_array_equal(r["X"], local["X"])
    # a Dask worker's BLAS may thread differently: equal to rounding
    np.testing.assert_allclose(r["F"], local["F"], rtol=1e-9)


def test_infeasible_candidates_keep_their_constraint_values(tmp_path):
    text = DEFAULT_PARAMS.read_text().replace("torque: [25.0, 12.0, 7.1, 16.0, 3.0, 5.0]",
                                              "torque: [25.0, 1.0, 7.1, 16.0, 3.0, 5.0]")
    params = tmp_path / "tight.yaml"
    params.write_text(text)
    problem = WeldTrajectoryProblem(params)
    out = problem.evaluate(np.array([[0.035, 0.036, 0.016]]), return_as_dictionary=True)
    g = out["G"][0]
    assert g[3] > 0                       # motor 2 needs ~2 N m > 1 N m
    assert np.all(g[:3] < 0)
    assert g[3] == pytest.approx(1.97 / 1.0 - 1, abs=0.05)


def test_failing_candidate_is_marked_and_the_run_goes_on(tmp_path, monkeypatch):
    real = optimize.worker_evaluator

    class Broken:
        def __init__(self, ev):
            self.ev, self.length = ev, ev.length

        def evaluate(self, law):
            if law.v_max > 0.036:
                raise RuntimeError("simulation produced non-finite torch")
            return self.ev.evaluate(law)

    monkeypatch.setattr(optimize, "worker_evaluator", lambda *a: Broken(real(*a)))
    r = run_nsga2(tiny(gen=2), tmp_path, log=lambda s: None)
    rows = list(csv.DictReader(open(tmp_path / "evaluations.csv")))
    failed = [row for row in rows if row["status"] != "ok"]
    assert failed and all(row["status"] == "failed: simulation produced non-finite torch" for row in failed)
    assert all(float(row["v_max"]) > 0.036 for row in failed)
    assert all(float(x[0]) <= 0.036 for x, g in zip(r["X"], r["G"]) if np.all(g <= 0))


def test_halving_the_step_changes_every_objective_by_less_than_1_percent():
    laws = [("double_s", (0.035, 0.036, 0.016)), ("double_s", (0.0445, 0.0376, 0.0454)),
            ("double_s", (0.0281, 0.0157, 0.0136))]
    coarse = CandidateEvaluator()                                  # the default step
    st = coarse.settings
    fine = CandidateEvaluator(settings=EvaluatorSettings(flex_step=st.flex_step / 2, log_every=2 * st.log_every))
    for name, x in laws:
        a, _ = coarse.evaluate(coarse.law(name, *x))
        b, _ = fine.evaluate(fine.law(name, *x))
        for key in ("Ob1_s", "Ob2_J", "Ob3_mm"):
            assert a[key] == pytest.approx(b[key], rel=0.01), key


@pytest.mark.slow
def test_fast_diagram_matches_the_reference_diagram():
    """The optimiser's diagram against the full one (CLIK, plant, 132-DOF structure, Newmark 1 ms
    re-assembled every step): Ob1 exact, Ob2 within 0.5 %, Ob3 within 3 %, peak motor torque
    within 2 %.  (Measured for scheme B: 0.003 % and 0.4 %.)"""
    ev = CandidateEvaluator()
    for x in [(0.035, 0.036, 0.016), (0.0445, 0.0376, 0.0454)]:
        law = ev.law("double_s", *x)
        fast, _ = ev.evaluate(law)
        ref, _ = ev.evaluate(law, reference=True)
        assert fast["Ob1_s"] == ref["Ob1_s"]
        assert fast["Ob2_J"] == pytest.approx(ref["Ob2_J"], rel=0.005)
        assert fast["Ob3_mm"] == pytest.approx(ref["Ob3_mm"], rel=0.03)
        np.testing.assert_allclose(fast["peak_motor_torque_Nm"], ref["peak_motor_torque_Nm"], rtol=0.02)
