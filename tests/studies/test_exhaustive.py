"""The greedy hypervolume subset that a front of k points is held to, against brute force."""
import itertools

import numpy as np
import pytest

from weld_robot.studies.exhaustive import greedy_subset
from weld_robot.optimisation.frame import ObjectiveFrame


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_greedy_subset_is_near_the_best_subset_found_by_brute_force(seed):
    """On a random non-dominated 3-objective front of 10 points: k = 1 is the best single point,
    every k is within 1 - 1/e of the brute-force best (submodularity) and at most it, all 10
    points give the whole front's hypervolume, and the hypervolume grows with k."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(0.05, 1.0, size=(10, 2))
    F = np.column_stack([X[:, 0], X[:, 1], 1.5 - X.sum(axis=1)])      # a plane: none dominates another
    frame = ObjectiveFrame((0.0, 0.0, -0.5), (1.0, 1.0, 1.4))
    last = 0.0
    for k in range(1, 11):
        idx, hv = greedy_subset(F, frame, k)
        best = max(frame.hypervolume(F[list(c)]) for c in itertools.combinations(range(10), k))
        assert len(set(idx.tolist())) == k and hv == pytest.approx(frame.hypervolume(F[idx]))
        assert (1 - 1 / np.e) * best <= hv <= best + 1e-12
        assert hv >= last
        last = hv
        if k == 1:
            assert hv == pytest.approx(best)
    assert last == pytest.approx(frame.hypervolume(F))


def test_greedy_subset_refuses_a_bad_size():
    with pytest.raises(ValueError, match="k = 0"):
        greedy_subset(np.ones((3, 3)), ObjectiveFrame((0, 0, 0), (2, 2, 2)), 0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_lazy_greedy_chooses_what_the_plain_greedy_chooses(seed):
    """On a random 40-point front, every k: the same points in the same order, and the same
    hypervolume, as re-evaluating every remaining point's gain at every choice."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(0.05, 1.0, size=(40, 2))
    F = np.column_stack([X[:, 0], X[:, 1], 1.5 - X.sum(axis=1)])
    frame = ObjectiveFrame((0.0, 0.0, -0.5), (1.0, 1.0, 1.4))
    chosen, rest = [], list(range(len(F)))
    for k in range(1, 13):
        hv_with = [frame.hypervolume(F[chosen + [j]]) for j in rest]
        chosen.append(rest.pop(int(np.argmax(hv_with))))
        idx, hv = greedy_subset(F, frame, k)
        assert idx.tolist() == chosen and hv == max(hv_with)
