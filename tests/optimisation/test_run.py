import csv
import dataclasses as dc
import subprocess
import sys
import time

import numpy as np
import pytest

from weld_robot.optimisation import problem as problem_module
from weld_robot.optimisation.config import prepare_problem
from weld_robot.optimisation.frame import objective_frame
from weld_robot.optimisation.problem import WeldTrajectoryProblem
from weld_robot.optimisation.run import RunSettings, run_optimisation
from weld_robot.optimisation.runner import BatchRunner, shared_pool
from weld_robot.cli.jobs import optimise

from conftest import QUICK
from hypervolume import frame_hypervolume

PAPER = prepare_problem(stepping=QUICK)       # the paper's problem at the optimiser's fidelity


def tiny(**kw) -> RunSettings:
    return RunSettings(**({"problem": PAPER, "pop": 8, "gen": 3, "seed": 7, "workers": 1} | kw))


def quiet(s):
    pass


def test_tiny_nsga2_end_to_end_and_deterministic(tmp_path):
    a = run_optimisation(tiny(), tmp_path / "a", log=quiet)
    b = run_optimisation(tiny(), tmp_path / "b", log=quiet)
    assert a["n_eval"] == b["n_eval"] == 24
    np.testing.assert_array_equal(a["F"], b["F"])
    np.testing.assert_array_equal(a["X"], b["X"])
    # objectives are physical: durations within the bounds' dual-S durations, positive energy
    assert np.all((a["F"][:, 0] > 5) & (a["F"][:, 0] < 12)) and np.all(a["F"][:, 1] > 0)
    assert len(a["history"]) == 3 and len(a["evaluations"]) == 24


def test_the_evaluations_are_what_each_generation_evaluated(tmp_path):
    """One row per evaluation, with the generation that evaluated it: generation 1 the initial
    population, then each generation's offspring (never the survivors again); every individual of
    the final population is among them, with its objectives."""
    r = run_optimisation(tiny(gen=4), tmp_path, log=quiet)
    rows = r["evaluations"]
    assert len(rows) == r["n_eval"] == 32
    assert [sum(e["generation"] == g for e in rows) for g in (1, 2, 3, 4)] == [8, 8, 8, 8]
    X = np.array([e["X"] for e in rows])
    assert len(np.unique(X, axis=0)) == len(X)
    for x, f in zip(r["X"], r["F"]):
        k = int(np.flatnonzero(np.all(X == x, axis=1))[0])
        np.testing.assert_array_equal(rows[k]["F"], f)


@pytest.mark.parametrize("workers, batch", [(2, None), (1, 3), (2, 5)])
def test_same_front_whatever_the_workers_or_the_batch_size(tmp_path, workers, batch):
    ref = run_optimisation(tiny(), tmp_path / "ref", log=quiet)
    other = run_optimisation(tiny(workers=workers, batch=batch), tmp_path / "other", log=quiet)
    np.testing.assert_array_equal(ref["X"], other["X"])
    # the pool's workers run single-threaded BLAS, and batches round differently: equal to rounding
    np.testing.assert_allclose(ref["F"], other["F"], rtol=1e-9)


def test_runners_in_a_shared_pool_use_one_pool_and_score_as_alone():
    """Two runners of two different problems inside one ``shared_pool`` run on the same worker
    pool, which outlives each runner's close and is closed when the context ends; each scores as
    a runner in this process does (to rounding: the workers run single-threaded BLAS)."""
    other = prepare_problem(stepping=QUICK, overrides={"limits.torque": [25.0, 1.0, 7.1, 16.0, 3.0, 5.0]})
    X = np.array([[0.035, 0.036, 0.016], [0.0445, 0.0376, 0.0454], [0.03, 0.02, 0.02]])
    with BatchRunner(PAPER, workers=1) as a, BatchRunner(other, workers=1) as b:
        alone = [a(X), b(X)]
    with shared_pool(2):
        with BatchRunner(PAPER, workers=2, batch=1) as a:
            pool, first = a._pool, a(X)
        assert pool is not None and pool._state == "RUN"           # not closed with its runner
        with BatchRunner(other, workers=2, batch=1) as b:
            assert b._pool is pool
            second = b(X)
    assert pool._state != "RUN"
    for got, ref in zip([first, second], alone):
        np.testing.assert_allclose([r["F"] for r in got], [r["F"] for r in ref], rtol=1e-9)
        np.testing.assert_allclose([r["G"] for r in got], [r["G"] for r in ref], rtol=1e-9, atol=1e-12)
    assert alone[1][0]["G"][3] > 0 and alone[0][0]["G"][3] < 0      # the two problems differ


def test_the_hypervolume_frame_comes_from_the_bounds_corners(tmp_path):
    """The frame is the objectives' range over the 8 corners (fastest and slowest dual-S among
    them), the same for every run of the problem; the front's hypervolume never falls."""
    with BatchRunner(PAPER, workers=1) as runner:
        frame = objective_frame(runner, PAPER)
        lo, hi = PAPER.bounds()
        slowest, fastest = runner(np.array([lo, hi]))
    assert frame.ideal[0] == pytest.approx(fastest["F"][0]) and frame.nadir[0] == pytest.approx(slowest["F"][0])
    r = run_optimisation(tiny(gen=4), tmp_path, log=quiet)
    assert r["frame"] == frame
    hv = [h["hypervolume"] for h in r["history"]]
    assert np.all(np.diff(hv) >= -1e-12)
    # the last generation's hypervolume is the volume its feasible front dominates in the frame,
    # measured by brute force
    feasible = r["F"][np.all(r["G"] <= 0, axis=1)]
    assert hv[-1] == pytest.approx(frame_hypervolume(feasible, frame.ideal, frame.nadir), rel=1e-9)


def test_resume_after_a_kill(tmp_path):
    out = tmp_path / "run"
    script = ("import sys\nfrom weld_robot.optimisation.run import RunSettings\n"
              "from weld_robot.optimisation.config import prepare_problem\n"
              "from weld_robot.scenario import SteppingSettings\n"
              "from weld_robot.cli.jobs import optimise\n"
              "if __name__ == '__main__':\n"
              f"    problem = prepare_problem(stepping=SteppingSettings(**{dc.asdict(QUICK)!r}))\n"
              "    optimise(RunSettings(problem, pop=8, gen=4, seed=3, workers=1), sys.argv[1])\n")
    (tmp_path / "go.py").write_text(script)
    p = subprocess.Popen([sys.executable, str(tmp_path / "go.py"), str(out)], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 300
    while time.time() < deadline:
        h = out / "history.csv"
        if h.exists() and len(h.read_text().splitlines()) >= 3:   # two generations done
            break
        time.sleep(0.02)
    p.kill(); p.wait()
    done_before = len((out / "history.csv").read_text().splitlines()) - 1
    assert 2 <= done_before < 4, "the run was not interrupted mid-way"
    lines = []
    resumed = optimise(RunSettings(PAPER, pop=8, gen=4, seed=3, workers=1), out, log=lines.append)
    assert lines[0].startswith(f"resuming after generation {done_before}")
    fresh = optimise(RunSettings(PAPER, pop=8, gen=4, seed=3, workers=1), tmp_path / "fresh", log=quiet)
    np.testing.assert_array_equal(resumed["F"], fresh["F"])
    assert resumed["n_eval"] == fresh["n_eval"]
    assert (out / "evaluations.csv").read_text() == (tmp_path / "fresh" / "evaluations.csv").read_text()


def test_resume_refuses_other_settings(tmp_path):
    run_optimisation(RunSettings(PAPER, pop=6, gen=1, seed=1, workers=1), tmp_path, log=quiet)
    with pytest.raises(ValueError, match="is another run: pop = 6 there, 8 here"):
        run_optimisation(RunSettings(PAPER, pop=8, gen=1, seed=1, workers=1), tmp_path, log=quiet)


def test_resume_refuses_a_checkpoint_of_another_scenario_and_says_so(tmp_path):
    """The same settings on a changed scenario (here: an override of its torque limits) is
    another problem: refused, naming the scenario as what differs."""
    run_optimisation(RunSettings(PAPER, pop=6, gen=1, seed=1, workers=1), tmp_path, log=quiet)
    other = prepare_problem(stepping=QUICK, overrides={"limits.torque": [25.0, 12.0, 7.1, 16.0, 3.0, 6.0]})
    with pytest.raises(ValueError, match="is another run: the scenario differs"):
        run_optimisation(RunSettings(other, pop=6, gen=1, seed=1, workers=1), tmp_path, log=quiet)


def test_resume_refuses_a_checkpoint_of_an_older_version(tmp_path):
    """A checkpoint that keeps its evaluations the old way (a list of the survivors, no blocks)
    is refused in one line, and left as it was."""
    import pickle
    run_optimisation(RunSettings(PAPER, pop=6, gen=1, seed=1, workers=1), tmp_path, log=quiet)
    ckpt = tmp_path / "checkpoint.pkl"
    state = pickle.loads(ckpt.read_bytes())
    state["evaluations"] = state.pop("blocks")
    ckpt.write_bytes(pickle.dumps(state))
    before = ckpt.read_bytes()
    with pytest.raises(ValueError, match="older version of weld_robot"):
        run_optimisation(RunSettings(PAPER, pop=6, gen=2, seed=1, workers=1), tmp_path, log=quiet)
    assert ckpt.read_bytes() == before


def test_dask_runner_against_a_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        r = run_optimisation(tiny(gen=2, scheduler=cluster.scheduler_address), tmp_path, log=quiet)
    local = run_optimisation(tiny(gen=2), tmp_path / "local", log=quiet)
    np.testing.assert_array_equal(r["X"], local["X"])
    # a Dask worker's BLAS may thread differently: equal to rounding
    np.testing.assert_allclose(r["F"], local["F"], rtol=1e-9)


def test_infeasible_candidates_keep_their_constraint_values(tmp_path):
    tight = prepare_problem(stepping=QUICK, overrides={"limits.torque": [25.0, 1.0, 7.1, 16.0, 3.0, 5.0]})
    problem = WeldTrajectoryProblem(tight)
    out = problem.evaluate(np.array([[0.035, 0.036, 0.016]]), return_as_dictionary=True)
    g = out["G"][0]
    assert g[3] > 0                       # motor 2 needs ~2 N m > 1 N m
    assert np.all(g[:3] < 0)
    assert g[3] == pytest.approx(1.97 / 1.0 - 1, abs=0.05)


def test_a_failing_candidate_is_marked_and_its_batch_goes_on(tmp_path, monkeypatch):
    """Candidates whose simulation turns non-finite are scored failed with the reason; the others
    of the same batch keep their scores."""
    real = problem_module.simulate

    def broken(plan, laws, **kwargs):
        recs = real(plan, laws, **kwargs)
        return [dc.replace(r, torch_vibration=r.torch_vibration * np.nan) if law.v_max > 0.036 else r
                for law, r in zip(laws, recs)]

    monkeypatch.setattr(problem_module, "simulate", broken)
    X = np.array([[0.030, 0.02, 0.02], [0.040, 0.02, 0.02], [0.032, 0.03, 0.03]])
    res = problem_module.evaluate_rows(PAPER, X)
    assert [r["status"] for r in res] == ["ok", "failed: simulation produced non-finite torch_vibration", "ok"]
    alone = problem_module.evaluate_rows(PAPER, X[[0]])[0]
    np.testing.assert_allclose(res[0]["F"], alone["F"], rtol=1e-9)
    r = optimise(tiny(gen=2), tmp_path, log=quiet)
    rows = list(csv.DictReader(open(tmp_path / "evaluations.csv")))
    failed = [row for row in rows if row["status"] != "ok"]
    assert failed and all(float(row["v_max"]) > 0.036 for row in failed)
    # every scored row keeps its torch path error: the uncompensated sag, 3.6-7.5 mm along the arc
    assert all(3.0 < float(row["path_error_max_mm"]) < 8.0 for row in rows if row["status"] == "ok")
    assert all(float(x[0]) <= 0.036 for x, g in zip(r["X"], r["G"]) if np.all(g <= 0))


def test_bad_law_or_vibration_name_is_refused():
    with pytest.raises(ValueError, match="law 'cubic' does not exist; choose one of double_s"):
        prepare_problem(law="cubic", stepping=QUICK)
    with pytest.raises(ValueError, match="vibration objective 'rms' does not exist"):
        prepare_problem(vibration="rms", stepping=QUICK)


def test_an_unknown_algorithm_is_refused_by_name():
    with pytest.raises(ValueError, match=r"algorithm 'moead' does not exist; choose one of nsga2, sms-emoa"):
        tiny(algorithm="moead")


def test_sms_emoa_runs_records_and_resumes_like_nsga2(tmp_path):
    """SMS-EMOA (beyond the paper) with the paper's operators: a population of offspring per
    generation, recorded like NSGA-II's; deterministic; not NSGA-II's front; interrupted after a
    generation it resumes from its checkpoint to the uninterrupted run's front; and a checkpoint
    of NSGA-II is not resumed by it."""
    a = run_optimisation(tiny(algorithm="sms-emoa", gen=4), tmp_path / "a", log=quiet)
    assert a["algorithm"] == "sms-emoa" and a["n_eval"] == 32
    assert [sum(e["generation"] == g for e in a["evaluations"]) for g in (1, 2, 3, 4)] == [8, 8, 8, 8]

    class Interrupted(Exception):
        pass

    def stop_after_two(state):
        if len(state["history"]) == 2:
            raise Interrupted
    with pytest.raises(Interrupted):
        run_optimisation(tiny(algorithm="sms-emoa", gen=4), tmp_path / "b", log=quiet, on_generation=stop_after_two)
    lines = []
    b = run_optimisation(tiny(algorithm="sms-emoa", gen=4), tmp_path / "b", log=lines.append)
    assert lines[0].startswith("resuming after generation 2")
    np.testing.assert_array_equal(a["X"], b["X"])
    np.testing.assert_array_equal(a["F"], b["F"])
    nsga = run_optimisation(tiny(gen=4), tmp_path / "n", log=quiet)
    assert not np.array_equal(np.sort(nsga["X"], axis=0), np.sort(a["X"], axis=0))
    with pytest.raises(ValueError, match="algorithm = nsga2 there, sms-emoa here"):
        run_optimisation(tiny(algorithm="sms-emoa", gen=4), tmp_path / "n", log=quiet)


def test_sms_emoas_survival_drops_the_least_hypervolume_in_the_runs_frame(rng):
    """From 12 mutually non-dominated points (on a sphere's octant, some beyond the reference
    point), keeping k drops, one at a time, the point whose loss costs the least hypervolume in
    the run's frame (ObjectiveFrame.hypervolume with and without it): the same survivors as that
    greedy removal computed independently."""
    from pymoo.core.population import Population
    from pymoo.core.problem import Problem
    from weld_robot.optimisation.frame import FrameHypervolumeSurvival, ObjectiveFrame
    d = np.abs(rng.normal(size=(12, 3)))
    F = 2.0 + 3.0 * d / np.linalg.norm(d, axis=1, keepdims=True)        # in [2, 5]^3, non-dominated
    frame = ObjectiveFrame(ideal=(2.0, 2.0, 2.0), nadir=(4.0, 4.5, 5.0))
    problem = Problem(n_var=1, n_obj=3)
    for k in (11, 6):
        survivors = FrameHypervolumeSurvival(frame).do(problem, Population.new("F", F), n_survive=k)
        keep = list(range(len(F)))
        while len(keep) > k:
            whole = frame.hypervolume(F[keep])
            loss = [whole - frame.hypervolume(F[[j for j in keep if j != i]]) for i in keep]
            keep.pop(int(np.argmin(loss)))
        assert sorted(map(tuple, survivors.get("F"))) == sorted(map(tuple, F[keep])), k
