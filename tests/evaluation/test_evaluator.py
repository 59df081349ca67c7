"""The evaluator: scheme B pinned through the experiment a user runs, and batches."""
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

# Scheme B (0.035, 0.036, 0.016) through experiments/simulate_candidate.py.  Pinned values and
# why they moved (Ob1 and Ob2 never did):
# - issue 9's layout: the fast diagram used to log the torch one step late and re-time it, and Drake
#   orders a logger and an update at the same instant by their float times, so 15 % of the old
#   samples were labelled one step early; and the Ritz basis keeps the static directions it used
#   to drop.  Ob3 0.007567976325097514 -> 0.007567653173669185 mm.
# - issue 10's calibration (the modal-fidelity issue): physical sections and the fitted pin
#   stiffnesses instead of thin cranks.  Ob3 -> 0.010770095671749101 mm.
# - issue 13 (weld-quality metrics): the structure is stepped as its deviation from the
#   quasi-static response, the static map's change along s a ramp over each step; the old tables
#   interpolated the step's transition matrices along s, a bias of the order of the step in the
#   oscillation that the cruise metric exposed.  Ob3 -> 0.01077678548865281 mm (the 0.5 ms
#   reference: 0.010792 mm).
PINNED_B = {"Ob1_s": 8.889138407326728, "Ob2_J": 29.46520242827178, "Ob3_mm": 0.01077678548865281}


def test_scheme_B_through_the_experiment_is_pinned(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / "simulate_candidate.py"), "--out", "c"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "c" / "candidate.json").read_text())
    for key, value in PINNED_B.items():
        assert c[key] == pytest.approx(value, rel=1e-9), key


def test_a_batch_of_five_scores_as_five_single_runs(evaluator):
    """Five random candidates of different durations in one diagram: every objective and metric
    as in five single-candidate runs, to 1e-9."""
    ev = evaluator
    rng = np.random.default_rng(11)
    lo, hi = ev.task.lower, ev.task.upper
    laws = [ev.law("double_s", *x) for x in rng.uniform(lo, hi, size=(5, 3))]
    assert np.ptp([law.duration for law in laws]) > 0.5
    batch = ev.evaluate_batch(laws)
    for law, (m, rec) in zip(laws, batch):
        alone, _ = ev.evaluate(law)
        assert rec.t[-1] == pytest.approx(law.duration + ev.config.hold, abs=ev.settings.flex_step * ev.settings.log_every)
        for key in ("Ob1_s", "Ob2_J", "Ob3_mm", "Ob3_total_mm", "residual_rms_mm", "residual_peak_mm"):
            assert m[key] == pytest.approx(alone[key], rel=1e-9), key
        for key, value in alone["constraints"].items():
            assert m["constraints"][key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
